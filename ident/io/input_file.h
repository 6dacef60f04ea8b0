#pragma once
// Every file hydroid reads from the command line or a configuration goes through here first: it
// must be a regular file (a symlink to one is fine), not a directory, FIFO, socket or device such as
// /dev/zero, which would block or be read forever, and no larger than a cap, so that a wrong path
// cannot make hydroid read 100 GB into memory.
//
// Caps (bytes), each raised or lowered by an environment variable (docs/data.md, "File limits"):
//   data files (CSV, .mat, FRF CSV):                         2 GiB, HYDROID_MAX_DATA_FILE_SIZE
//   JSON files (parameter files, fit configurations,
//               sidecars, generate specs):                  64 MiB, HYDROID_MAX_JSON_FILE_SIZE
// A value is a whole number of bytes with an optional suffix k, M or G (KiB, MiB, GiB): "512M".

#include <cstdint>
#include <string>

namespace hydroid {

enum class InputFileKind {
  data,  ///< CSV, .mat, FRF CSV
  json,  ///< parameter file, fit configuration, sidecar, generate spec
};

/// The cap for `kind` in bytes: the environment variable's value, else the default. Throws
/// InputError naming the variable when its value is not a size.
std::uintmax_t max_input_file_size(InputFileKind kind);

/// Name of the environment variable that sets the cap for `kind`.
const char* max_input_file_size_variable(InputFileKind kind);

/// Throws InputError naming `path` when it is missing or unreadable ("cannot open WHAT: reason"),
/// a directory ("is a directory; expected a WHAT"), not a regular file ("is not a regular file (a
/// FIFO); expected a WHAT") or larger than the cap (its size, the cap and the variable that sets
/// it). `what` is e.g. "data file", "sidecar", "parameter file".
void check_input_file(const std::string& path, const std::string& what, InputFileKind kind);

/// check_input_file, then the whole contents. Reads at most cap + 1 bytes, so a file that grows
/// while it is read is refused as too large, not read forever.
std::string read_input_file(const std::string& path, const std::string& what, InputFileKind kind);

/// "1.5 GiB", "64 MiB", "812 bytes": a size for messages.
std::string format_file_size(std::uintmax_t bytes);

}  // namespace hydroid
