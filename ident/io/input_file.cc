#include "ident/io/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "ident/core/input_error.h"

namespace hydroid {
namespace {

constexpr std::uintmax_t kKiB = 1024;
constexpr std::uintmax_t kMiB = 1024 * kKiB;
constexpr std::uintmax_t kGiB = 1024 * kMiB;
/// Default caps: the largest bundled record is a few MB; 2 GiB holds hours at 10 kHz and 20 channels.
constexpr std::uintmax_t kDefaultMaxDataFileSize = 2 * kGiB;
/// The largest bundled JSON file is a few kB; 64 MiB holds any hand- or script-written configuration.
constexpr std::uintmax_t kDefaultMaxJsonFileSize = 64 * kMiB;

/// "512M" -> 512 MiB; false when `text` is not a whole number with an optional k/M/G.
bool parse_size(const std::string& text, std::uintmax_t* bytes) {
  if (text.empty()) return false;
  std::size_t digits = 0;
  std::uintmax_t value = 0;
  while (digits < text.size() && text[digits] >= '0' && text[digits] <= '9') {
    const std::uintmax_t digit = static_cast<std::uintmax_t>(text[digits] - '0');
    if (value > (UINTMAX_MAX - digit) / 10) return false;
    value = value * 10 + digit;
    ++digits;
  }
  if (digits == 0) return false;
  const std::string suffix = text.substr(digits);
  std::uintmax_t scale = 1;
  if (suffix == "k" || suffix == "K") scale = kKiB;
  else if (suffix == "M") scale = kMiB;
  else if (suffix == "G") scale = kGiB;
  else if (!suffix.empty()) return false;
  if (value > UINTMAX_MAX / scale) return false;
  *bytes = value * scale;
  return true;
}

const char* file_type_name(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a file";
}

/// Throws unless `status` is of a regular file no larger than the cap.
void check_status(const std::string& path, const std::string& what, InputFileKind kind, const struct stat& status) {
  if (S_ISDIR(status.st_mode)) throw InputError({path, 0, 0}, "is a directory; expected a " + what);
  if (!S_ISREG(status.st_mode)) {
    throw InputError({path, 0, 0}, std::string("is not a regular file (") + file_type_name(status.st_mode) +
                                       "); expected a " + what);
  }
  const std::uintmax_t cap = max_input_file_size(kind);
  const auto size = static_cast<std::uintmax_t>(status.st_size);
  if (size > cap) {
    throw InputError({path, 0, 0}, "is " + format_file_size(size) + ", larger than the " + format_file_size(cap) +
                                       " limit for a " + what + "; set the environment variable " +
                                       max_input_file_size_variable(kind) + " (e.g. =8G) to raise it");
  }
}

/// Closes a file descriptor on every path out.
struct FileDescriptor {
  int fd = -1;
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

const char* max_input_file_size_variable(InputFileKind kind) {
  return kind == InputFileKind::data ? "HYDROID_MAX_DATA_FILE_SIZE" : "HYDROID_MAX_JSON_FILE_SIZE";
}

std::uintmax_t max_input_file_size(InputFileKind kind) {
  const char* variable = max_input_file_size_variable(kind);
  const char* value = std::getenv(variable);
  if (value == nullptr || *value == '\0') {
    return kind == InputFileKind::data ? kDefaultMaxDataFileSize : kDefaultMaxJsonFileSize;
  }
  std::uintmax_t bytes = 0;
  if (!parse_size(value, &bytes) || bytes == 0) {
    throw InputError(std::string("environment variable ") + variable + "='" + value +
                     "': expected a positive whole number of bytes with an optional suffix k, M or G (e.g. 8G)");
  }
  return bytes;
}

std::string format_file_size(std::uintmax_t bytes) {
  char buffer[48];
  if (bytes >= kGiB) {
    std::snprintf(buffer, sizeof buffer, "%.3g GiB", static_cast<double>(bytes) / static_cast<double>(kGiB));
  } else if (bytes >= kMiB) {
    std::snprintf(buffer, sizeof buffer, "%.3g MiB", static_cast<double>(bytes) / static_cast<double>(kMiB));
  } else if (bytes >= kKiB) {
    std::snprintf(buffer, sizeof buffer, "%.3g KiB", static_cast<double>(bytes) / static_cast<double>(kKiB));
  } else {
    std::snprintf(buffer, sizeof buffer, "%ju bytes", bytes);
  }
  return buffer;
}

void check_input_file(const std::string& path, const std::string& what, InputFileKind kind) {
  struct stat status {};
  // stat follows symbolic links: a link to /dev/zero is judged by what it points at.
  if (::stat(path.c_str(), &status) != 0) {
    throw InputError({path, 0, 0}, "cannot open " + what + ": " + std::strerror(errno));
  }
  check_status(path, what, kind, status);
}

std::string read_input_file(const std::string& path, const std::string& what, InputFileKind kind) {
  check_input_file(path, what, kind);
  // O_NONBLOCK: should the path have been replaced by a FIFO since the check, open does not wait
  // for a writer; fstat below then refuses it.
  FileDescriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (file.fd < 0) throw InputError({path, 0, 0}, "cannot open " + what + ": " + std::strerror(errno));
  struct stat status {};
  if (::fstat(file.fd, &status) != 0) {
    throw InputError({path, 0, 0}, "cannot read " + what + ": " + std::strerror(errno));
  }
  check_status(path, what, kind, status);

  const std::uintmax_t cap = max_input_file_size(kind);
  std::string contents;
  contents.reserve(static_cast<std::size_t>(status.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(file.fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError({path, 0, 0}, "cannot read " + what + ": " + std::strerror(errno));
    }
    if (n == 0) break;
    contents.append(buffer, static_cast<std::size_t>(n));
    if (contents.size() > cap) {
      throw InputError({path, 0, 0}, "grew beyond the " + format_file_size(cap) + " limit for a " + what +
                                         " while it was read; set the environment variable " +
                                         max_input_file_size_variable(kind) + " to raise it");
    }
  }
  return contents;
}

}  // namespace hydroid
