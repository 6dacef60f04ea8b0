#include "ident/io/output_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "ident/core/input_error.h"

namespace hydroid {

namespace {
/// The folder `path` would be created in must exist and be writable.
void check_parent_writable(const std::string& path) {
  std::error_code ignored;
  const std::filesystem::path target(path);
  const std::filesystem::path dir = target.has_parent_path() ? target.parent_path() : ".";
  if (!std::filesystem::is_directory(dir, ignored)) {
    throw InputError({path, 0, 0}, "cannot write: directory '" + dir.string() + "' does not exist");
  }
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    throw InputError({path, 0, 0}, "cannot write: directory '" + dir.string() + "' is not writable (" +
                                       std::strerror(errno) + ")");
  }
}
}  // namespace

void check_may_write(const std::string& path, bool force) {
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) {
    throw InputError({path, 0, 0}, "is a directory; expected an output file name");
  }
  if (!force && std::filesystem::exists(path)) {
    throw InputError({path, 0, 0}, "output file exists; not overwritten (use --force to replace it)");
  }
  // The file is written as a temporary beside it and renamed: its folder must exist and be writable.
  check_parent_writable(path);
}

void check_may_create_directory(const std::string& path, bool force) {
  std::error_code ignored;
  if (std::filesystem::exists(path, ignored) && !force) {
    throw InputError({path, 0, 0}, "report directory exists; use --force to replace it");
  }
  if (std::filesystem::exists(path, ignored) && !std::filesystem::is_directory(path, ignored)) {
    throw InputError({path, 0, 0}, "exists and is not a directory; expected a report directory");
  }
  check_parent_writable(path);
}

void write_file_atomically(const std::string& path, const std::string& contents, bool force) {
  check_may_write(path, force);
  const std::filesystem::path target(path);
  const std::filesystem::path dir = target.has_parent_path() ? target.parent_path() : ".";
  if (!std::filesystem::is_directory(dir)) {
    throw InputError({path, 0, 0}, "cannot write: directory '" + dir.string() + "' does not exist");
  }
  const std::string temporary =
      (dir / ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()))).string();
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError({path, 0, 0}, "cannot write: " + std::string(std::strerror(errno)));
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) {
      std::remove(temporary.c_str());
      throw InputError({path, 0, 0}, "cannot write (disk full?)");
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    throw InputError({path, 0, 0}, "cannot write: " + reason);
  }
}

}  // namespace hydroid
