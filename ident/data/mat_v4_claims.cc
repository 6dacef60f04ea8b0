// Level-4 MAT file claims (see mat_v4_claims.h). Each variable: a 20-byte header of five int32
// (type MOPT, rows, columns, imaginary flag, name length), the name, then the data. MOPT = 1000 M +
// 100 O + 10 P + T: M the byte order (0 little-, 1 big-endian IEEE), O = 0, P the element type
// (double, single, int32, int16, uint16, uint8), T the matrix type (full, text, sparse).

#include "ident/data/mat_v4_claims.h"

#include <cstdint>
#include <cstring>
#include <optional>
#include <string>

#include "ident/core/input_error.h"
#include "ident/data/mat_v5_claims.h"

namespace hydroid::data_detail {
namespace {

constexpr std::size_t kHeaderBytes = 20;
constexpr std::int32_t kLargestType = 4052;  // M = 4 (the format's last byte order), P = 5, T = 2
constexpr int kElementBytes[] = {8, 4, 4, 2, 2, 1};

std::int32_t int32_at(const std::string& contents, std::size_t at, bool swap) {
  std::uint32_t value = 0;
  std::memcpy(&value, contents.data() + at, 4);
  if (swap) value = __builtin_bswap32(value);
  return static_cast<std::int32_t>(value);
}

/// Element bytes and byte order of a MOPT word as libmatio reads it; nothing if it is not v4.
struct Type {
  int element_bytes = 0;
  bool swap = false;
};
std::optional<Type> type_of(const std::string& contents, std::size_t at) {
  std::int32_t mopt = int32_at(contents, at, false);
  if (mopt < 0 || mopt > kLargestType) mopt = int32_at(contents, at, true);
  if (mopt < 0 || mopt > kLargestType) return std::nullopt;
  const int m = mopt / 1000, o = mopt / 100 % 10, p = mopt / 10 % 10, t = mopt % 10;
  if (m > 1 || o != 0 || p > 5 || t > 2) return std::nullopt;  // VAX, Cray or not a v4 header
  Type type;
  type.element_bytes = kElementBytes[p];
  type.swap = m == 1;  // big-endian data on this little-endian host
  return type;
}

}  // namespace

void check_mat_v4_claims(const std::string& path, const std::string& contents) {
  const std::optional<MatHeader> header = mat_header(contents);
  if (header && (header->version == kMatLevel5 || header->version == kMatV73)) return;
  const auto refuse = [&](std::size_t at, const std::string& what) {
    throw InputError({path, 0, 0}, "the v4 variable at byte " + std::to_string(at) + " " + what +
                                       ": the file is corrupt");
  };
  for (std::size_t at = 0; at + kHeaderBytes <= contents.size();) {
    const auto type = type_of(contents, at);
    if (!type) return;  // libmatio stops here too (refused if it is the first)
    const std::int64_t rows = int32_at(contents, at + 4, type->swap);
    const std::int64_t columns = int32_at(contents, at + 8, type->swap);
    const bool complex = int32_at(contents, at + 12, type->swap) != 0;
    const std::int64_t name_bytes = int32_at(contents, at + 16, type->swap);
    const std::size_t left = contents.size() - at - kHeaderBytes;
    if (rows < 0 || columns < 0)
      refuse(at, "declares " + std::to_string(rows) + " x " + std::to_string(columns) + " elements");
    if (name_bytes < 1) return;  // libmatio refuses a name shorter than its terminator
    if (static_cast<std::uint64_t>(name_bytes) > left)
      refuse(at, "declares a name of " + std::to_string(name_bytes) + " bytes, more than the " + std::to_string(left) +
                     " left in the file");
    // In double: rows x columns x bytes x 2 of two int32 claims fits exactly, and never wraps.
    const double data_bytes =
        static_cast<double>(rows) * static_cast<double>(columns) * type->element_bytes * (complex ? 2.0 : 1.0);
    const std::size_t after_name = left - static_cast<std::size_t>(name_bytes);
    if (data_bytes > static_cast<double>(after_name))
      refuse(at, "declares " + std::to_string(rows) + " x " + std::to_string(columns) + (complex ? " complex" : "") +
                     " elements of " + std::to_string(type->element_bytes) + " bytes, more than the " +
                     std::to_string(after_name) + " bytes left in the file");
    at += kHeaderBytes + static_cast<std::size_t>(name_bytes) + static_cast<std::size_t>(data_bytes);
  }
}

}  // namespace hydroid::data_detail
