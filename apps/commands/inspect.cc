// hydroid inspect DATA [--map col=name ...] [--unit col=unit ...] [--mat-variable NAME] [--json]
// Loads a dataset through the data contract (ident/data/experiment.h) and prints what a fit would
// see: file, sidecar metadata, sampling, per-signal statistics in SI, and findings (gaps, clipping,
// constant signals; rules in ident/data/summary.h), the hold of each signal, and signals derived by
// the sidecar's "derive" block with how they were made. Bad input exits 2 with file:line:column.

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/column_flags.h"
#include "apps/command_registry.h"
#include "ident/data/experiment.h"
#include "ident/data/summary.h"

namespace hydroid {
namespace {

struct InspectArgs {
  std::string data;
  ColumnFlags columns;  ///< --map, --unit
  std::string mat_variable;
  bool json = false;
};

std::string num(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

std::string unit_text(const SignalSummary& s) {
  const std::string si = s.si_unit.empty() ? "?" : s.si_unit;
  if (s.file_unit.empty() || s.file_unit == s.si_unit) return si;
  return s.file_unit + " -> " + si;
}

/// The file column a signal was read from, or "(derived)".
std::string column_text(const SignalSummary& s) { return s.derivation.empty() ? s.source_column : "(derived)"; }

std::string pad(const std::string& text, std::size_t width) {
  return text.size() >= width ? text + " " : text + std::string(width - text.size(), ' ');
}

/// Word-wraps `text` to lines of at most `width` characters; continuation lines start with `indent`.
std::string wrap(const std::string& text, std::size_t width, const std::string& indent) {
  std::string out;
  std::size_t line_length = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find(' ', start);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(start, end - start);
    if (line_length > 0 && line_length + 1 + word.size() > width) {
      out += "\n" + indent;
      line_length = 0;
    } else if (line_length > 0) {
      out += ' ';
      ++line_length;
    }
    out += word;
    line_length += word.size();
    start = end + 1;
  }
  return out;
}

nlohmann::json to_json(const Experiment& e, const ExperimentSummary& s) {
  nlohmann::json out;
  out["file"] = e.path;
  out["sidecar"] = e.sidecar_path;
  out["sha256"] = e.sha256;
  out["description"] = e.description;
  out["rig"] = e.rig;
  out["samples"] = s.samples;
  out["t_start"] = s.t_start;
  out["t_end"] = s.t_end;
  out["duration"] = s.duration;
  out["uniform"] = s.uniform;
  out["sample_rate"] = s.sample_rate;
  out["mean_step"] = s.mean_step;
  out["median_step"] = s.median_step;
  out["min_step"] = s.min_step;
  out["max_step"] = s.max_step;
  out["time"] = {{"column", e.time_column}, {"file_unit", e.time_unit}, {"si_unit", "s"}};
  nlohmann::json signals = nlohmann::json::array();
  for (const auto& sig : s.signals) {
    nlohmann::json clips = nlohmann::json::array();
    for (const auto& c : sig.clipping) {
      clips.push_back({{"at", c.at_max ? "max" : "min"}, {"value", c.value}, {"samples", c.samples},
                       {"runs", c.runs}, {"fraction", c.fraction}, {"first_time", c.first_time}});
    }
    signals.push_back({{"name", sig.name}, {"column", sig.source_column}, {"file_unit", sig.file_unit},
                       {"si_unit", sig.si_unit}, {"min", sig.min}, {"max", sig.max}, {"mean", sig.mean},
                       {"std", sig.std}, {"constant", sig.constant}, {"clipping", clips},
                       {"outside_range", sig.outside_range}, {"noise_std", sig.noise_std}, {"hold", sig.hold},
                       {"hold_source", sig.hold_source}, {"derived", !sig.derivation.empty()},
                       {"derivation", sig.derivation}});
  }
  out["signals"] = signals;
  nlohmann::json gaps = nlohmann::json::array();
  for (const auto& g : s.gaps) {
    gaps.push_back({{"index", g.index}, {"t_before", g.t_before}, {"t_after", g.t_after}, {"step", g.step}});
  }
  out["gaps"] = gaps;
  nlohmann::json processing = nlohmann::json::array();
  for (const auto& step : e.processing) {
    processing.push_back({{"description", step.description}, {"dropped_start", step.dropped_start},
                          {"dropped_end", step.dropped_end}});
  }
  out["processing"] = processing;
  return out;
}

void print_text(const Experiment& e, const ExperimentSummary& s, std::ostream& out) {
  out << "file:        " << e.path << "\n";
  if (!e.sidecar_path.empty()) out << "sidecar:     " << e.sidecar_path << "\n";
  const std::string indent(13, ' ');
  if (!e.description.empty()) out << "description: " << wrap(e.description, 87, indent) << "\n";
  if (!e.rig.empty()) out << "rig:         " << wrap(e.rig, 87, indent) << "\n";
  out << "sha256:      " << e.sha256 << "\n";
  out << "samples:     " << s.samples << "\n";
  out << "duration:    " << num(s.duration) << " s (t = " << num(s.t_start) << " .. " << num(s.t_end) << " s"
      << (e.time_unit.empty() || e.time_unit == "s" ? "" : ", file unit " + e.time_unit) << ")\n";
  out << "sample rate: " << num(s.sample_rate) << " Hz";
  if (s.uniform) {
    out << " (uniform, step " << num(s.mean_step) << " s)\n";
  } else {
    out << " (mean; NOT uniform: step min " << num(s.min_step) << " s, median " << num(s.median_step)
        << " s, max " << num(s.max_step) << " s)\n";
  }

  for (const auto& step : e.processing) {
    out << "processing:  " << wrap(step.description, 87, indent);
    if (step.dropped_start + step.dropped_end > 0) {
      out << "; dropped " << step.dropped_start << " samples at the start, " << step.dropped_end << " at the end";
    }
    out << "\n";
  }

  std::size_t name_w = 6, col_w = 8, unit_w = 6;
  for (const auto& sig : s.signals) {
    name_w = std::max(name_w, sig.name.size() + 2);
    col_w = std::max(col_w, column_text(sig).size() + 2);
    unit_w = std::max(unit_w, unit_text(sig).size() + 2);
  }
  out << "signals:\n  " << pad("name", name_w) << pad("column", col_w) << pad("unit", unit_w)
      << pad("min", 14) << pad("max", 14) << pad("mean", 14) << pad("std", 14) << "hold\n";
  for (const auto& sig : s.signals) {
    out << "  " << pad(sig.name, name_w) << pad(column_text(sig), col_w) << pad(unit_text(sig), unit_w)
        << pad(num(sig.min), 14) << pad(num(sig.max), 14) << pad(num(sig.mean), 14) << pad(num(sig.std), 14)
        << sig.hold << "\n";
  }
  bool any_derived = false;
  for (const auto& sig : s.signals) {
    if (sig.derivation.empty()) continue;
    if (!any_derived) out << "derived signals:\n";
    any_derived = true;
    out << "  " << pad(sig.name, name_w) << wrap(sig.derivation + "; noise std " +
                                                      (sig.noise_std > 0.0 ? num(sig.noise_std) +
                                                           (sig.si_unit.empty() || sig.si_unit == "1" ? "" : " " + sig.si_unit)
                                                                           : std::string("not stated")),
                                                  85 - name_w, std::string(2 + name_w, ' '))
        << "\n";
  }

  out << "findings:\n";
  if (s.gaps.empty()) {
    out << "  gaps:      none (no step > " << num(SummaryRules::gap_factor) << " x median step)\n";
  } else {
    out << "  gaps:      " << s.gaps.size() << " step(s) > " << num(SummaryRules::gap_factor) << " x median step "
        << num(s.median_step) << " s:";
    constexpr std::size_t shown = 5;
    for (std::size_t i = 0; i < s.gaps.size() && i < shown; ++i) {
      out << (i ? "," : "") << " " << num(s.gaps[i].step) << " s after t = " << num(s.gaps[i].t_before) << " s";
    }
    if (s.gaps.size() > shown) out << ", ... (" << s.gaps.size() - shown << " more; --json lists all)";
    out << "\n";
  }
  bool any_clip = false;
  for (const auto& sig : s.signals) {
    for (const auto& c : sig.clipping) {
      out << "  clipping:  " << sig.name << " sits at its " << (c.at_max ? "max " : "min ") << num(c.value) << " "
          << (sig.si_unit.empty() || sig.si_unit == "1" ? "" : sig.si_unit + " ") << "in " << c.runs << " run(s) of >= "
          << SummaryRules::clip_min_run << " samples, " << c.samples << " samples (" << num(100.0 * c.fraction)
          << " %), first at t = " << num(c.first_time) << " s\n";
      any_clip = true;
    }
  }
  if (!any_clip) out << "  clipping:  none\n";
  std::string constants;
  for (const auto& sig : s.signals) {
    if (sig.constant) constants += (constants.empty() ? "" : ", ") + sig.name + " = " + num(sig.min);
  }
  out << "  constant:  " << (constants.empty() ? "none" : constants) << "\n";
  bool any_range = false;
  for (const auto& sig : s.signals) {
    if (!sig.outside_range) continue;
    out << "  range:     " << sig.name << " leaves its contract range [" << num(sig.range_lower) << ", "
        << num(sig.range_upper) << "]: min " << num(sig.min) << ", max " << num(sig.max)
        << " (normalise it, e.g. --unit COLUMN=% for a percentage)\n";
    any_range = true;
  }
  if (!any_range) out << "  range:     ok\n";
}

std::function<int()> setup(CLI::App& app) {
  auto args = std::make_shared<InspectArgs>();
  app.add_option("DATA", args->data, "data file (.csv with optional NAME.json sidecar, or .mat)")->required();
  args->columns.add_to(app);
  app.add_option("--mat-variable", args->mat_variable, ".mat only: the struct variable to read, e.g. data1");
  app.add_flag("--json", args->json, "print the summary as JSON");
  return [args]() {
    LoadOptions options = args->columns.load_options();
    options.mat_variable = args->mat_variable;
    const Experiment experiment = load_experiment(args->data, options);
    const ExperimentSummary summary = summarize(experiment);
    if (args->json) {
      std::cout << to_json(experiment, summary).dump(2) << "\n";
    } else {
      print_text(experiment, summary, std::cout);
    }
    return 0;
  };
}

const bool registered = register_command({"inspect", "Summarise a dataset: sampling, signals in SI, gaps, clipping", setup});

}  // namespace
}  // namespace hydroid
