#pragma once
// What a MAT v5 file's element tags claim, checked before libmatio reads them. libmatio allocates
// what a header declares as soon as it reads it (Mat_VarReadNextInfo: one matvar per declared struct
// field, before hydroid can look at the count), so a 622-byte file declaring 67 million fields cost
// 12 GB (found by fuzz/mat_reader_fuzz.cc). Format: MathWorks, "MAT-File Format" (v5/v7 level 5).

#include <cstdint>
#include <optional>
#include <string>

namespace hydroid::data_detail {

/// Deflate's largest expansion (RFC 1951: a 258-byte match per 2 bits, ~1032:1): the most data a
/// compressed variable (v5) or an HDF5-filtered dataset (v7.3) can hold per stored byte.
inline constexpr double kMaxDeflateExpansion = 1032.0;

/// The 128-byte header's version word (kMatLevel5, kMatV73 or another) and byte order, or nothing
/// when `contents` has no "IM"/"MI" marker (libmatio then reads the file as v4).
struct MatHeader {
  std::uint16_t version = 0;
  bool swapped = false;  ///< "MI": written on a machine of the other byte order
};
inline constexpr std::uint16_t kMatLevel5 = 0x0100;
inline constexpr std::uint16_t kMatV73 = 0x0200;  ///< HDF5, read by libmatio through HDF5
std::optional<MatHeader> mat_header(const std::string& contents);

/// Throws InputError naming `path` when an element of the level-5 MAT file `contents` claims more
/// than it can hold: a variable larger than what is left of the file (or, compressed, more than
/// deflate's largest expansion of its compressed bytes), a struct's field-name block or field count,
/// or a cell's element count, larger than its variable, or nesting deeper than 32 levels. Files that
/// are not level 5 (v4, v7.3/HDF5) are left to libmatio.
void check_mat_v5_claims(const std::string& path, const std::string& contents);

}  // namespace hydroid::data_detail
