#pragma once
// Writes an Experiment as a contract CSV (README "Data contract"): optional '#' comment lines, a
// header row `t,NAME,...`, then one row per sample, every value in SI with the shortest decimal
// text that reads back to the identical double (std::to_chars), so write -> load round-trips
// exactly. Output goes through write_file_atomically (never a partial file; --force to replace).

#include <string>
#include <vector>

#include "ident/data/experiment.h"

namespace hydroid {

struct CsvWriteOptions {
  /// Signals to write, in this order, after `t`; empty = all signals of the experiment in order.
  std::vector<std::string> signals;
  /// Lines written before the header, each prefixed with "# " (a line with '\n' becomes several).
  std::vector<std::string> comments;
  /// Replace an existing file (the --force flag).
  bool force = false;
};

/// The CSV text. Throws InputError (via Experiment::require) naming a requested signal that is
/// missing; std::invalid_argument if a signal's length differs from the time vector (a bug).
std::string format_csv(const Experiment& experiment, const CsvWriteOptions& options = {});

/// format_csv written atomically to `path`.
void write_csv(const std::string& path, const Experiment& experiment, const CsvWriteOptions& options = {});

}  // namespace hydroid
