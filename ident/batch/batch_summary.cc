#include "ident/batch/batch_summary.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "ident/core/input_error.h"
#include "ident/core/number_text.h"
#include "ident/io/input_file.h"
#include "ident/io/output_file.h"
#include "ident/params/parameter_set.h"

namespace hydroid::batch {
namespace {

namespace fs = std::filesystem;

std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string number_cell(const std::optional<double>& v) { return v ? fmt::format("{}", *v) : ""; }

nlohmann::ordered_json optional_number(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return nullptr;
  return *v;
}

/// Fills a finished item's row from its files; false (and the row failed) when they cannot be read.
void read_outputs(const BatchManifest& manifest, SummaryRow* row) {
  const std::vector<std::string> outputs = item_outputs(manifest, row->item);
  row->output = outputs.front();
  try {
    if (manifest.kind == BatchKind::kDiagnose) {
      const std::string path = outputs.back();
      const ParsedJson<nlohmann::json> report =
          parse_json(read_input_file(path, "diagnosis report", InputFileKind::json), path, {"diagnosis report", {}});
      if (!report.value.is_object() || !report.value.contains("verdict") || !report.value["verdict"].is_string())
        throw InputError({path, 0, 0}, "diagnosis report without a \"verdict\" string");
      row->verdict = report.value["verdict"].get<std::string>();
      std::error_code error;
      if (!fs::exists(row->output, error)) {
        row->output.clear();
        row->values.assign(manifest.summary_parameters.size(), SummaryValue{});
        return;
      }
    }
    const ParameterSet set = parameter_set_from_text(
        read_input_file(row->output, "parameter file", InputFileKind::json), row->output);
    for (const std::string& name : manifest.summary_parameters) {
      SummaryValue v;
      if (const Parameter* p = set.find(name)) {
        v.value = p->value;
        v.standard_error = p->standard_error;
        v.unit = p->unit;
      }
      row->values.push_back(v);
    }
  } catch (const InputError& e) {
    row->outcome.status = ItemStatus::kFailed;
    row->outcome.exit_class = 2;
    row->outcome.error = std::string("cannot read the item's result: ") + e.what();
    row->values.assign(manifest.summary_parameters.size(), SummaryValue{});
  }
}

}  // namespace

int BatchSummary::exit_code() const {
  int code = 0;
  for (const SummaryRow& row : rows)
    if (row.outcome.status == ItemStatus::kFailed) code = std::max(code, row.outcome.exit_class);
  return code;
}

BatchSummary summarise(const BatchManifest& manifest, const std::vector<ItemOutcome>& outcomes) {
  BatchSummary s;
  s.kind = manifest.kind;
  s.parameters = manifest.summary_parameters;
  s.drift_sigma = manifest.drift_sigma;
  for (std::size_t i = 0; i < manifest.items.size() && i < outcomes.size(); ++i) {
    SummaryRow row;
    row.item = manifest.items[i];
    row.outcome = outcomes[i];
    if (row.outcome.status == ItemStatus::kFailed) {
      row.values.assign(manifest.summary_parameters.size(), SummaryValue{});
    } else {
      read_outputs(manifest, &row);
    }
    switch (row.outcome.status) {
      case ItemStatus::kDone: ++s.done; break;
      case ItemStatus::kSkipped: ++s.skipped; break;
      case ItemStatus::kFailed: ++s.failed; break;
    }
    s.rows.push_back(std::move(row));
  }

  for (std::size_t k = 0; k < s.parameters.size(); ++k) {
    std::map<std::string, std::vector<TrendPoint>> by_rig;
    std::map<std::string, std::string> unit;
    for (const SummaryRow& row : s.rows) {
      const SummaryValue& v = row.values[k];
      if (row.outcome.status == ItemStatus::kFailed || !v.value) continue;
      by_rig[row.item.rig].push_back(
          {row.item.name, row.item.date, *v.value, v.standard_error ? *v.standard_error : std::nan("")});
      unit[row.item.rig] = v.unit;
    }
    for (auto& [rig, points] : by_rig)
      s.trends.push_back(fit_trend(s.parameters[k], rig, unit[rig], std::move(points), s.drift_sigma));
  }
  return s;
}

std::string summary_csv(const BatchSummary& s) {
  std::ostringstream out;
  out << "item,rig,date,test,status,exit_class,output";
  if (s.kind == BatchKind::kDiagnose) out << ",verdict";
  for (const std::string& p : s.parameters) out << "," << csv_cell(p) << "," << csv_cell(p + ".standard_error");
  out << ",error,note\n";
  for (const SummaryRow& r : s.rows) {
    out << csv_cell(r.item.name) << "," << csv_cell(r.item.rig) << "," << csv_cell(r.item.date) << ","
        << csv_cell(r.item.test) << "," << to_string(r.outcome.status) << "," << r.outcome.exit_class << ","
        << csv_cell(r.outcome.status == ItemStatus::kFailed ? "" : r.output);
    if (s.kind == BatchKind::kDiagnose) out << "," << csv_cell(r.verdict);
    for (const SummaryValue& v : r.values) out << "," << number_cell(v.value) << "," << number_cell(v.standard_error);
    out << "," << csv_cell(r.outcome.error) << "," << csv_cell(r.outcome.note) << "\n";
  }
  return out.str();
}

std::vector<std::string> drift_lines(const BatchSummary& s) {
  std::vector<std::string> lines;
  for (const ParameterTrend& t : s.trends) {
    if (!t.drifting) continue;
    lines.push_back(t.parameter + " on rig " + (t.rig.empty() ? "(none)" : t.rig) + " (" +
                    (t.slope > 0 ? "+" : "") + message_number(t.slope, 3) + " " + t.unit + " per " + t.x_unit + ", " +
                    message_number(std::fabs(t.slope) / t.slope_standard_error, 3) + " standard errors)");
  }
  return lines;
}

nlohmann::ordered_json summary_json(const BatchSummary& s) {
  nlohmann::ordered_json j;
  j["kind"] = s.kind == BatchKind::kDiagnose ? "diagnose" : "fit";
  j["items"] = s.rows.size();
  j["done"] = s.done;
  j["skipped"] = s.skipped;
  j["failed"] = s.failed;
  j["exit_code"] = s.exit_code();  // also for launchers that hide it (mpirun --enable-recovery)
  j["drift_sigma"] = s.drift_sigma;
  nlohmann::ordered_json drifting = nlohmann::ordered_json::array();
  for (const ParameterTrend& t : s.trends)
    if (t.drifting) drifting.push_back({{"parameter", t.parameter}, {"rig", t.rig}});
  j["drifting"] = drifting;
  j["drift_lines"] = drift_lines(s);
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const SummaryRow& r : s.rows) {
    nlohmann::ordered_json row;
    row["item"] = r.item.name;
    row["rig"] = r.item.rig;
    row["date"] = r.item.date;
    row["test"] = r.item.test;
    row["recordings"] = r.item.experiments;
    if (!r.item.validation.empty()) row["validation"] = r.item.validation;
    row["status"] = to_string(r.outcome.status);
    row["exit_class"] = r.outcome.exit_class;
    row["seconds"] = r.outcome.seconds;
    if (r.outcome.status != ItemStatus::kFailed) row["output"] = r.output;
    if (s.kind == BatchKind::kDiagnose) row["verdict"] = r.verdict;
    nlohmann::ordered_json values = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < s.parameters.size(); ++k) {
      const SummaryValue& v = r.values[k];
      if (!v.value) continue;
      values[s.parameters[k]] = {{"value", optional_number(v.value)},
                                 {"standard_error", optional_number(v.standard_error)},
                                 {"unit", v.unit}};
    }
    row["parameters"] = values;
    if (!r.outcome.error.empty()) row["error"] = r.outcome.error;
    if (!r.outcome.note.empty()) row["note"] = r.outcome.note;
    rows.push_back(row);
  }
  j["rows"] = rows;
  nlohmann::ordered_json trends = nlohmann::ordered_json::array();
  for (const ParameterTrend& t : s.trends) {
    nlohmann::ordered_json tj;
    tj["parameter"] = t.parameter;
    tj["rig"] = t.rig;
    tj["unit"] = t.unit;
    tj["x"] = t.x_label;
    tj["slope_per"] = t.x_unit;
    tj["items"] = t.points.size();
    tj["weighted"] = t.weighted;
    tj["intercept"] = optional_number(t.intercept);
    tj["slope"] = optional_number(t.slope);
    tj["slope_standard_error"] = optional_number(t.slope_standard_error);
    tj["birge_ratio"] = optional_number(t.birge_ratio);
    tj["change"] = optional_number(t.change);
    tj["drifting"] = t.drifting;
    trends.push_back(tj);
  }
  j["trends"] = trends;
  return j;
}

void write_summary(const BatchSummary& summary, const BatchManifest& manifest) {
  const fs::path folder(manifest.output);
  write_file_atomically((folder / "summary.csv").string(), summary_csv(summary), true);
  write_file_atomically((folder / "summary.json").string(), summary_json(summary).dump(2) + "\n", true);
}

}  // namespace hydroid::batch
