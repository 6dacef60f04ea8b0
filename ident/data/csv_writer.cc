#include "ident/data/csv_writer.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "ident/core/run_failure.h"
#include "ident/io/output_file.h"

namespace hydroid {
namespace {

void append_number(std::string& out, double value) {
  char buffer[32];
  // Shortest representation that round-trips (C++17 <charconv>, GCC >= 11); picks fixed or
  // scientific, whichever is shorter ("250000", "1e+05").
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

}  // namespace

std::string format_csv(const Experiment& experiment, const CsvWriteOptions& options) {
  std::vector<const Signal*> columns;
  if (options.signals.empty()) {
    for (const auto& signal : experiment.signals) columns.push_back(&signal);
  } else {
    for (const auto& name : options.signals) {
      experiment.require_any_unit(name, "the CSV writer");
      columns.push_back(experiment.find(name));
    }
  }
  for (const Signal* signal : columns) {
    if (signal->values.size() != experiment.time.size()) {
      throw std::invalid_argument("format_csv: signal '" + signal->name + "' has " +
                                  std::to_string(signal->values.size()) + " values for " +
                                  std::to_string(experiment.time.size()) + " time samples");
    }
    if (signal->name.find_first_of(",\n\r") != std::string::npos || signal->name.empty()) {
      throw std::invalid_argument("format_csv: signal name '" + signal->name + "' cannot be a CSV header");
    }
    // hydroid never writes a cell its own loader refuses: a non-finite value is a failed run.
    for (std::size_t i = 0; i < signal->values.size(); ++i) {
      if (!std::isfinite(signal->values[i]) || !std::isfinite(experiment.time[i])) {
        throw RunFailure("not written: signal '" + signal->name + "' is not finite at sample " +
                         std::to_string(i + 1) + " (t = " + std::to_string(experiment.time[i]) + " s)");
      }
    }
  }

  std::string out;
  out.reserve(experiment.time.size() * (columns.size() + 1) * 12 + 256);
  for (const auto& comment : options.comments) {
    std::size_t start = 0;
    for (;;) {
      const std::size_t newline = comment.find('\n', start);
      out += "# ";
      out.append(comment, start, newline == std::string::npos ? std::string::npos : newline - start);
      out += '\n';
      if (newline == std::string::npos) break;
      start = newline + 1;
    }
  }
  out += 't';
  for (const Signal* signal : columns) {
    out += ',';
    out += signal->name;
  }
  out += '\n';
  for (std::size_t i = 0; i < experiment.time.size(); ++i) {
    append_number(out, experiment.time[i]);
    for (const Signal* signal : columns) {
      out += ',';
      append_number(out, signal->values[i]);
    }
    out += '\n';
  }
  return out;
}

void write_csv(const std::string& path, const Experiment& experiment, const CsvWriteOptions& options) {
  check_may_write(path, options.force);
  write_file_atomically(path, format_csv(experiment, options), options.force);
}

}  // namespace hydroid
