#include "ident/report/from_batch.h"

#include <algorithm>
#include <filesystem>

#include "ident/core/number_text.h"

namespace hydroid {

ReportData batch_report(const batch::BatchSummary& s, const batch::BatchManifest& manifest) {
  ReportData report;
  report.kind = ReportKind::kBatch;
  report.title = "hydroid batch: " + std::filesystem::path(manifest.path).filename().string();
  const std::vector<std::string> drifts = batch::drift_lines(s);
  std::string line = std::to_string(s.rows.size()) + " items: " + std::to_string(s.done) + " run, " +
                     std::to_string(s.skipped) + " up to date, " + std::to_string(s.failed) + " failed.";
  line += drifts.empty() ? " No parameter drifts." : " Drifting:";
  for (std::size_t i = 0; i < drifts.size(); ++i) line += (i ? "; " : " ") + drifts[i];
  report.summary = line + (drifts.empty() ? "" : ".");

  for (const batch::ParameterTrend& t : s.trends) {
    TrendSeries series;
    series.parameter = t.parameter;
    series.group = t.rig.empty() ? "(none)" : t.rig;
    series.unit = t.unit;
    series.x_label = t.x_label;
    series.x_unit = t.x_unit;
    series.x = t.x;
    for (const batch::TrendPoint& p : t.points) {
      series.value.push_back(p.value);
      series.standard_error.push_back(p.standard_error);
    }
    series.intercept = t.intercept;
    series.slope = t.slope;
    series.slope_standard_error = t.slope_standard_error;
    series.drifting = t.drifting;
    report.trends.push_back(std::move(series));
  }

  TextTable& table = report.items;
  table.header = {"Item", "Rig", "Date", "Test", "Status"};
  if (s.kind == batch::BatchKind::kDiagnose) table.header.push_back("Verdict");
  for (const std::string& p : s.parameters) table.header.push_back(p);
  table.header.push_back("Error");
  // A note (a retry after a lost MPI rank) is rare: its column only when some item has one.
  const bool notes = std::any_of(s.rows.begin(), s.rows.end(), [](const batch::SummaryRow& r) { return !r.outcome.note.empty(); });
  if (notes) table.header.push_back("Note");
  for (const batch::SummaryRow& r : s.rows) {
    std::vector<std::string> cells = {r.item.name, r.item.rig, r.item.date, r.item.test, batch::to_string(r.outcome.status)};
    if (s.kind == batch::BatchKind::kDiagnose) cells.push_back(r.verdict);
    for (const batch::SummaryValue& v : r.values) {
      std::string cell;
      if (v.value) cell = message_number(*v.value, 5) + (v.standard_error ? " ± " + message_number(*v.standard_error, 2) : "");
      cells.push_back(cell);
    }
    cells.push_back(r.outcome.error);
    if (notes) cells.push_back(r.outcome.note);
    table.rows.push_back(std::move(cells));
    table.row_class.push_back(batch::to_string(r.outcome.status));
  }
  report.provenance.configuration = manifest.json;
  return report;
}

}  // namespace hydroid
