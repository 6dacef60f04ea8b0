#pragma once
// Every file hydroid writes goes through here: written to a temporary file beside the target,
// flushed, then renamed over it, so a failure never leaves a partial output. An existing file is
// kept unless `force` is set (the --force flag of every command).

#include <string>

namespace hydroid {

/// Throws InputError if `path` exists and !force, or if the file cannot be written (names the path).
void write_file_atomically(const std::string& path, const std::string& contents, bool force);

/// For an output folder (an HTML report): throws InputError naming `path` if it exists and !force,
/// or its parent folder is missing or not writable. Commands call this before any work.
void check_may_create_directory(const std::string& path, bool force);

/// Throws InputError naming `path` if it is a directory, exists and !force, or its folder is missing
/// or not writable. Commands call this for every output before any work.
void check_may_write(const std::string& path, bool force);

}  // namespace hydroid
