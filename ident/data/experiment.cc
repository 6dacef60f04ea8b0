// load_experiment: reads the raw table (CSV or .mat), then applies the data contract: sidecar,
// column mapping, units to SI (ident/data/units.h), time checks and sampling detection.

#include "ident/data/experiment.h"

#include <algorithm>
#include <limits>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "ident/core/input_error.h"
#include "ident/data/derive.h"
#include "ident/data/raw_table.h"
#include "ident/data/sidecar.h"
#include "ident/data/units.h"
#include "ident/io/input_file.h"
#include "ident/io/sha256.h"

namespace hydroid {
namespace {

using data_detail::RawColumn;
using data_detail::RawTable;

/// Relative tolerance on the time step for "uniform sampling" (see Experiment::uniform_sampling).
constexpr double uniform_step_tolerance = 1e-6;

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

std::string column_list(const RawTable& table) {
  std::string out;
  for (const auto& column : table.columns) out += (out.empty() ? "" : ", ") + column.name;
  return out;
}

const RawColumn* find_column(const RawTable& table, const std::string& name) {
  for (const auto& column : table.columns) {
    if (column.name == name) return &column;
  }
  return nullptr;
}

/// Where a --map/--unit key or a sidecar key came from, for messages.
struct Origin {
  SourceLocation where;
  std::string what;  ///< e.g. "sidecar \"units\"" or "--unit"
};

}  // namespace

void parse_assignment(const std::string& flag, const std::string& text,
                      std::map<std::string, std::string>& into) {
  const std::size_t equals = text.find('=');
  if (equals == std::string::npos || equals == 0 || equals + 1 == text.size()) {
    throw InputError(flag + " '" + text + "': expected COLUMN=VALUE, e.g. " + flag +
                     (flag == "--unit" ? " p_chamber_1=bar" : flag == "--hold" ? " u=zero_order" : " p_chamber_1=pA"));
  }
  into[text.substr(0, equals)] = text.substr(equals + 1);
}

Experiment Experiment::leading(std::size_t samples) const {
  Experiment part = *this;
  if (samples >= time.size()) return part;
  part.time.resize(samples);
  for (auto& s : part.signals)
    if (s.values.size() > samples) s.values.resize(samples);
  part.processing.push_back({fmt::format("leading {} of {} samples", samples, time.size()), 0, time.size() - samples});
  return part;
}

const Signal* Experiment::find(const std::string& name) const {
  for (const auto& signal : signals) {
    if (signal.name == name) return &signal;
  }
  return nullptr;
}

InputHold Experiment::hold_of(const std::string& name) const {
  const Signal* signal = find(name);
  return signal != nullptr ? signal->hold : InputHold::linear;
}

const Signal* Experiment::bind(const std::string& name, const std::string& needed_by,
                               const std::string& role_unit) const {
  const Signal* signal = find(name);
  if (signal == nullptr) return nullptr;
  const StandardSignal* standard = find_standard_signal(name);
  const std::string wanted = !role_unit.empty() ? role_unit : standard != nullptr ? standard->si_unit : "";
  if (wanted.empty() || signal->si_unit.empty() || signal->si_unit == wanted) return signal;
  const std::string role = standard != nullptr && wanted == standard->si_unit ? standard->description : "its input";
  const std::string made = signal->derivation.empty() ? "column '" + signal->source_column + "'"
                                                      : "derived: " + signal->derivation;
  throw InputError({path, header_line, 0},
                   "signal '" + name + "' (" + made + ", unit '" +
                       (signal->file_unit.empty() ? signal->si_unit : signal->file_unit) + "' = " + signal->si_unit +
                       ") is read by " + needed_by + " as " + role + " [" + wanted + "], which needs a unit of " +
                       wanted + "; give the column's unit in " + wanted +
                       " (sidecar \"units\" or --unit), or map another column to '" + name + "'");
}

const std::vector<double>& Experiment::require(const std::string& name, const std::string& needed_by,
                                               const std::string& role_unit) const {
  if (const Signal* signal = bind(name, needed_by, role_unit)) return signal->values;
  return require_any_unit(name, needed_by);
}

const std::vector<double>& Experiment::require_any_unit(const std::string& name, const std::string& needed_by) const {
  if (const Signal* signal = find(name)) return signal->values;
  std::string available = "t";
  for (const auto& signal : signals) available += ", " + signal.name;
  const StandardSignal* standard = find_standard_signal(name);
  throw InputError({path, header_line, 0},
                   "signal '" + name + "'" +
                       (standard ? " (" + standard->description + " [" + standard->si_unit + "])" : "") +
                       " is needed by " + needed_by + " but the data lack it; the file has: " + available +
                       ". Name a column '" + name + "', or map one with --map COLUMN=" + name +
                       " or the sidecar's \"columns\": {\"COLUMN\": \"" + name + "\"}");
}

void Experiment::require_uniform_sampling(const std::string& method) const {
  if (uniform_sampling) return;
  double min_step = 0.0;
  double max_step = 0.0;
  double max_at = 0.0;
  for (std::size_t i = 1; i < time.size(); ++i) {
    const double step = time[i] - time[i - 1];
    if (i == 1 || step < min_step) min_step = step;
    if (i == 1 || step > max_step) {
      max_step = step;
      max_at = time[i - 1];
    }
  }
  throw InputError({path, 0, 0},
                   method + " needs uniformly sampled data, but the time steps of this file range from " +
                       number(min_step) + " s to " + number(max_step) + " s (largest after t = " +
                       number(max_at) + " s; uniform means every step within " + number(uniform_step_tolerance) +
                       " relative of the mean step). Resample the data to a fixed step first (a jittered clock: "
                       "sidecar or configuration key \"resample\": {\"tolerance\": 0.05}, docs/data.md).");
}

void Experiment::require_no_time_gaps(const std::string& method) const {
  if (time.size() < 3) return;
  std::vector<double> steps(time.size() - 1);
  for (std::size_t i = 1; i < time.size(); ++i) steps[i - 1] = time[i] - time[i - 1];
  const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  const double median = *middle;
  // After resampling or decimation the step found at load may no longer be in the time base.
  double largest = 0.0;
  std::size_t row = 0;
  for (std::size_t i = 1; i < time.size(); ++i) {
    if (time[i] - time[i - 1] > largest) {
      largest = time[i] - time[i - 1];
      row = i;
    }
  }
  if (!(largest > kMaxTimeGapInMedianSteps * median)) return;
  const SourceLocation where =
      row == largest_step_row && largest == largest_step ? largest_step_location : SourceLocation{path, 0, 0};
  throw InputError(where, "time gap: t jumps from " + number(time[row - 1]) + " s to " + number(time[row]) +
                              " s between samples " + std::to_string(row) + " and " + std::to_string(row + 1) +
                              ", a step of " + number(largest) + " s = " + number(largest / median) +
                              " times the median step " + number(median) + " s (limit " +
                              number(kMaxTimeGapInMedianSteps) + "); " + method +
                              " would integrate through the gap for " + number(time.back() - time.front()) +
                              " s where the samples cover " + number(median * static_cast<double>(time.size() - 1)) +
                              " s. Split the record at the gap into two experiments (or cut it)");
}

Experiment load_experiment(const std::string& path, const LoadOptions& options) {
  const std::string ext = lower_extension(path);
  RawTable table;
  if (ext == ".mat") {
    table = data_detail::read_mat_table(path, options.mat_variable);
  } else if (ext == ".csv") {
    table = data_detail::read_csv_table(path);
  } else {
    check_input_file(path, "data file", InputFileKind::data);
    throw InputError({path, 0, 0}, "unknown data file type '" + ext + "'; expected .csv or .mat");
  }

  Sidecar sidecar;
  const std::string sidecar_path = sidecar_path_for(path);
  if (std::filesystem::exists(sidecar_path)) sidecar = read_sidecar(sidecar_path);

  // Merge sidecar and command-line maps; the command line wins. Every key must name a column.
  auto merge = [&](const std::map<std::string, std::string>& from_sidecar, const std::string& section,
                   const std::map<std::string, std::string>& from_options, const std::string& flag,
                   const std::optional<LoadOptions::GivenAt>& given_at) {
    std::map<std::string, std::pair<std::string, Origin>> merged;
    for (const auto& [key, value] : from_sidecar) {
      Origin origin;
      origin.where = sidecar.locate(section, key);
      origin.what = "sidecar \"" + section + "\"";
      merged.insert_or_assign(key, std::make_pair(value, std::move(origin)));
    }
    for (const auto& [key, value] : from_options) {
      Origin origin;
      const auto at = given_at ? given_at->keys.find(key) : std::map<std::string, SourceLocation>::const_iterator();
      if (given_at && at != given_at->keys.end()) {
        origin.where = at->second;
        origin.what = given_at->what + " \"" + key + "\": \"" + value + "\"";
      } else {
        origin.where.file = path;
        origin.where.line = table.header_line;
        origin.what = flag + " " + key + "=" + value;
      }
      merged.insert_or_assign(key, std::make_pair(value, std::move(origin)));
    }
    for (const auto& [key, entry] : merged) {
      if (find_column(table, key) == nullptr) {
        throw InputError(entry.second.where, entry.second.what + ": key '" + key + "' names no column of " +
                                                 path + "; its columns are: " + column_list(table));
      }
    }
    return merged;
  };
  const auto mapping = merge(sidecar.columns, "columns", options.column_map, "--map", options.column_map_at);
  const auto units = merge(sidecar.units, "units", options.units, "--unit", options.units_at);
  const auto holds = merge(sidecar.hold, "hold", options.hold, "--hold", options.hold_at);
  for (const auto& [key, value] : sidecar.noise) {
    if (find_column(table, key) == nullptr) {
      throw InputError(sidecar.locate("noise", key), "sidecar \"noise\": key '" + key + "' names no column of " +
                                                         path + "; its columns are: " + column_list(table));
    }
  }

  // Signal name of each column.
  std::vector<std::string> names;
  for (const auto& column : table.columns) {
    const auto mapped = mapping.find(column.name);
    names.push_back(mapped != mapping.end() ? mapped->second.first : column.name);
  }
  // .mat: a field `time` is the time unless something else is named or mapped to `t`.
  if (!table.is_csv && std::find(names.begin(), names.end(), "t") == names.end()) {
    for (std::size_t j = 0; j < names.size(); ++j) {
      if (names[j] == "time") {
        names[j] = "t";
        break;
      }
    }
  }

  // Time column.
  std::size_t time_index = 0;
  if (table.is_csv) {
    if (names.front() != "t") {
      throw InputError(table.header(table.columns.front()),
                       "header: expected the first column to be 't' (time [s]), found '" + table.columns.front().name +
                           "'" + (names.front() != table.columns.front().name ? " mapped to '" + names.front() + "'" : "") +
                           "; rename it or map it with --map " + table.columns.front().name + "=t");
    }
  } else {
    const auto it = std::find(names.begin(), names.end(), "t");
    if (it == names.end()) {
      throw InputError({path, 0, 0}, "no time vector: expected a field or variable named 't' or 'time' "
                                     "(or one mapped to t with --map NAME=t); found: " + column_list(table));
    }
    time_index = static_cast<std::size_t>(it - names.begin());
  }
  // Unique signal names after mapping.
  for (std::size_t j = 0; j < names.size(); ++j) {
    for (std::size_t k = 0; k < j; ++k) {
      if (names[j] == names[k]) {
        throw InputError(table.header(table.columns[j]),
                         table.describe(table.columns[j]) + " and " + table.describe(table.columns[k]) +
                             " both give signal '" + names[j] + "'; expected each signal name once "
                             "(check the sidecar's \"columns\" and --map)");
      }
    }
  }

  const std::size_t rows = table.columns.front().values.size();
  if (rows < 2) {
    throw InputError({path, table.is_csv ? table.header_line : 0, 0},
                     "expected at least 2 samples (data rows after the header), found " + std::to_string(rows));
  }

  Experiment experiment;
  experiment.path = path;
  experiment.description = sidecar.description;
  experiment.rig = sidecar.rig;
  experiment.sidecar_path = sidecar.path;
  experiment.header_line = table.is_csv ? table.header_line : 0;
  experiment.sha256 = sha256_of_file(path);

  for (std::size_t j = 0; j < table.columns.size(); ++j) {
    RawColumn& column = table.columns[j];
    const StandardSignal* standard = find_standard_signal(names[j]);
    std::string file_unit;
    std::string si_unit = standard ? standard->si_unit : "";
    double factor = 1.0;
    if (const auto given = units.find(column.name); given != units.end()) {
      file_unit = given->second.first;
      const Origin& origin = given->second.second;
      const UnitScale* unit = find_unit(file_unit);
      if (unit == nullptr) {
        throw InputError(origin.where, origin.what + ": unknown unit '" + file_unit + "' for column '" +
                                           column.name + "'; known units: " + known_unit_names());
      }
      // A standard name reserves its unit only where a model reads the signal in that role
      // (Experiment::bind): a level record's column `y` in volts loads as volts. The time is read
      // here, so its unit is checked here.
      if (j == time_index && unit->si_unit != "s") {
        throw InputError(origin.where, origin.what + ": unit '" + file_unit + "' (" + unit->si_unit +
                                           ") does not fit the time column '" + column.name +
                                           "', which needs a unit of s");
      }
      si_unit = unit->si_unit;
      factor = unit->factor;
    }
    if (factor != 1.0) {
      // A value whose SI equivalent overflows (1e308 bar) is refused where it stands.
      for (std::size_t i = 0; i < column.values.size(); ++i) {
        const double si = column.values[i] * factor;
        if (!std::isfinite(si)) {
          throw InputError(table.at(i, column),
                           "value " + number(column.values[i]) + " " + file_unit + table.element(i, column) +
                               " in column '" + column.name + "' is beyond the range of a double in " + si_unit +
                               " (x " + number(factor) + "); expected a magnitude below " +
                               number(std::numeric_limits<double>::max() / std::abs(factor)) + " " + file_unit);
        }
        column.values[i] = si;
      }
    }
    if (j == time_index) {
      experiment.time = std::move(column.values);
      experiment.time_column = column.name;
      experiment.time_unit = file_unit;
      continue;
    }
    Signal signal;
    signal.name = names[j];
    signal.source_column = table.is_csv ? column.name : column.mat_path;
    signal.file_unit = file_unit;
    signal.si_unit = si_unit;
    signal.values = std::move(column.values);
    if (const auto noise = sidecar.noise.find(column.name); noise != sidecar.noise.end()) {
      signal.noise_std = noise->second * factor;
    }
    if (const auto hold = holds.find(column.name); hold != holds.end()) {
      const auto declared = input_hold_from_name(hold->second.first);
      if (!declared) {
        throw InputError(hold->second.second.where, hold->second.second.what + ": hold '" + hold->second.first +
                                                        "' for column '" + column.name +
                                                        "'; expected zero_order (held until the next sample) or linear");
      }
      signal.hold = *declared;
      signal.hold_source = options.hold.count(column.name) ? "configuration" : "sidecar";
    } else {
      signal.hold = standard_input_hold(signal.name);
      signal.hold_source = "default for " + signal.name;
    }
    experiment.signals.push_back(std::move(signal));
  }

  // Strictly increasing time.
  const RawColumn& time_column = table.columns[time_index];
  for (std::size_t i = 1; i < rows; ++i) {
    if (!(experiment.time[i] > experiment.time[i - 1])) {
      const SourceLocation previous = table.at(i - 1, time_column);
      throw InputError(table.at(i, time_column),
                       "time not strictly increasing" + table.element(i, time_column) + ": t = " +
                           number(experiment.time[i]) + " s after t = " + number(experiment.time[i - 1]) + " s" +
                           (table.is_csv ? " on line " + std::to_string(previous.line) : std::string()) +
                           "; expected each time larger than the one before");
    }
  }

  // The largest step, located while the rows are the file's (Experiment::require_no_time_gaps).
  for (std::size_t i = 1; i < rows; ++i) {
    const double step = experiment.time[i] - experiment.time[i - 1];
    if (step > experiment.largest_step) {
      experiment.largest_step = step;
      experiment.largest_step_row = i;
      experiment.largest_step_location = table.at(i, time_column);
    }
  }
  const double mean_step = (experiment.time.back() - experiment.time.front()) / static_cast<double>(rows - 1);
  experiment.sample_period = mean_step;
  experiment.uniform_sampling = true;
  for (std::size_t i = 1; i < rows; ++i) {
    if (std::abs(experiment.time[i] - experiment.time[i - 1] - mean_step) > uniform_step_tolerance * mean_step) {
      experiment.uniform_sampling = false;
      break;
    }
  }

  // The sidecar's resample / derive / decimate, then the configuration's. Rows keep their file
  // lines only while the time base is the one read.
  auto locate_row = [&](std::size_t row) {
    if (!experiment.processing.empty() || row >= rows) return SourceLocation{path, 0, 0};
    return table.at(row, time_column);
  };
  apply_signal_processing(experiment, sidecar.processing, locate_row);
  apply_signal_processing(experiment, options.processing, locate_row);
  return experiment;
}

}  // namespace hydroid
