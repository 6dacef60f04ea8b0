#include "ident/io/output_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "ident/core/input_error.h"

namespace hydroid {

void check_may_write(const std::string& path, bool force) {
  if (!force && std::filesystem::exists(path)) {
    throw InputError({path, 0, 0}, "output file exists; not overwritten (use --force to replace it)");
  }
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
