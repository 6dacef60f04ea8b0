// Level-5 MAT file claims, checked before libmatio believes them (see mat_v5_claims.h). The walk
// reads tags only: an element's claim is compared with the bytes its enclosing element declares,
// so the cost is linear in the bytes the file holds, whatever it claims.

#include "ident/data/mat_v5_claims.h"

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "ident/core/input_error.h"

namespace hydroid::data_detail {
namespace {

// Data types and array classes of the format that the walk needs.
constexpr std::uint32_t kMiInt8 = 1;
constexpr std::uint32_t kMiInt32 = 5;
constexpr std::uint32_t kMiUint32 = 6;
constexpr std::uint32_t kMiMatrix = 14;
constexpr std::uint32_t kMiCompressed = 15;
constexpr std::uint32_t kCellClass = 1;
constexpr std::uint32_t kStructClass = 2;
constexpr std::uint32_t kObjectClass = 3;

constexpr std::size_t kHeaderBytes = 128;
constexpr std::size_t kTagBytes = 8;  // the least any stored element (a field, a cell) takes
constexpr int kMaxNesting = 32;

/// One tag: what it says and where its data and the next element start (8-byte aligned).
struct Tag {
  std::uint32_t type = 0;
  std::uint64_t bytes = 0;
  std::size_t data_at = 0;
  std::uint64_t next = 0;  // may lie beyond the buffer: a claim, not a position yet
  bool small = false;      // type and size in one word, at most 4 bytes of data in the next
};

/// A buffer of level-5 elements in the file's byte order.
class ElementReader {
 public:
  ElementReader(const unsigned char* data, std::size_t size, bool swap) : data_(data), size_(size), swap_(swap) {}

  std::optional<std::uint32_t> word(std::uint64_t at) const {
    if (at + 4 > size_) return std::nullopt;
    std::uint32_t value = 0;
    std::memcpy(&value, data_ + at, 4);
    if (swap_) value = __builtin_bswap32(value);
    return value;
  }

  /// The tag at `at`, or nothing when the buffer ends inside it. Small elements (type and size in
  /// one word, data in the next) take 8 bytes.
  std::optional<Tag> tag(std::uint64_t at) const {
    const auto first = word(at);
    const auto second = word(at + 4);
    if (!first || !second) return std::nullopt;
    Tag tag;
    if ((*first >> 16) != 0) {
      tag.type = *first & 0xFFFF;
      tag.bytes = *first >> 16;
      tag.data_at = at + 4;
      tag.next = at + 8;
      tag.small = true;
    } else {
      tag.type = *first;
      tag.bytes = *second;
      tag.data_at = at + 8;
      tag.next = at + 8 + (tag.bytes + 7) / 8 * 8;
    }
    return tag;
  }

  std::size_t size() const { return size_; }
  const unsigned char* data() const { return data_; }

 private:
  const unsigned char* data_;
  std::size_t size_;
  bool swap_;
};

class ClaimCheck {
 public:
  explicit ClaimCheck(const std::string& path) : path_(path) {}

  /// The array element whose data starts at `begin` and is declared to end at `end` (a claim;
  /// the part beyond the buffer counts as missing), named `name` for messages ("" at the top level:
  /// its own name subelement, or `where` until that is read).
  void matrix(const ElementReader& reader, std::uint64_t begin, std::uint64_t end, const std::string& name,
              const std::string& where, int depth) const {
    if (depth > kMaxNesting) {
      refuse(name + ": nested deeper than " + std::to_string(kMaxNesting) + " levels");
    }
    end = std::min<std::uint64_t>(end, reader.size());
    std::string label = name.empty() ? where : name;
    // Each subelement must end inside its array: libmatio allocates what a tag declares.
    const auto inside = [&](std::uint64_t at, const char* what) -> std::optional<Tag> {
      const auto tag = reader.tag(at);
      if (tag && tag->small && tag->bytes > 4) {
        refuse(label + ": its " + what + " is a small data element declaring " + std::to_string(tag->bytes) +
               " bytes, more than the 4 it can hold: the file is corrupt");
      }
      if (tag && tag->next > end) {
        refuse(label + ": its " + what + " declares " + std::to_string(tag->bytes) + " bytes, more than the " +
               std::to_string(end > at ? end - at : 0) + " left in the variable (of " + std::to_string(end - begin) +
               " bytes held): the file is corrupt");
      }
      return tag;
    };
    const auto flags = inside(begin, "array-flags element");
    if (!flags) return;  // the data ends here: libmatio meets the same end
    // libmatio reads the flags as two words and the dimensions' tag right after them, whatever the
    // flags' tag declares; a walk that followed the declared size would check other dimensions
    // than libmatio allocates for (a 24-byte flags element hid a 1 x 536870913 struct, for which
    // libmatio callocs 16 GiB of field pointers).
    if (flags->small || flags->bytes != 8) {
      refuse(label + ": its array-flags element declares " + std::to_string(flags->bytes) +
             " bytes, not the 8 of the format: the file is corrupt");
    }
    if (flags->type != kMiUint32) {
      refuse(label + ": its array-flags element has data type " + std::to_string(flags->type) +
             ", not miUINT32 (6): the file is corrupt");
    }
    const auto flag_word = reader.word(flags->data_at);
    if (!flag_word) return;
    const std::uint32_t array_class = *flag_word & 0xFF;
    const auto dims = inside(flags->next, "dimensions element");
    if (!dims) return;
    // Of another type, libmatio reads the dimensions its own way (a 251-byte file's type-1280
    // dimensions made it allocate and fill 4 GB).
    if (dims->type != kMiInt32) {
      refuse(label + ": its dimensions element has data type " + std::to_string(dims->type) +
             ", not miINT32 (5): the file is corrupt");
    }
    double element_count = dims->bytes < 4 ? 0.0 : 1.0;  // double: a product of 32-bit claims must not wrap
    for (std::uint64_t at = dims->data_at; at + 4 <= dims->data_at + dims->bytes; at += 4) {
      const auto dim = reader.word(at);
      if (!dim) return;
      // A zero dimension empties the array whatever the others claim (an infinite product times 0
      // would be NaN: dozens of 2^32 dimensions overflow the double).
      element_count = *dim == 0 || element_count == 0.0 ? 0.0 : element_count * static_cast<double>(*dim);
    }
    const auto array_name = inside(dims->next, "name element");
    if (!array_name) return;
    if (name.empty()) label = variable_name(reader, *array_name, where);
    std::uint64_t at = array_name->next;

    if (array_class == kObjectClass) {  // its class name comes first
      const auto class_name = inside(at, "class-name element");
      if (!class_name) return;
      at = class_name->next;
    }
    if (array_class == kStructClass || array_class == kObjectClass) {
      const auto name_length_tag = inside(at, "field-name length element");
      if (!name_length_tag) return;
      const auto name_length = reader.word(name_length_tag->data_at);
      if (!name_length) return;
      const auto names = reader.tag(name_length_tag->next);
      if (!names) return;
      // A small element holds at most 4 bytes; one declaring more would have the names read
      // past its 8 bytes (and past the buffer: a 413-byte file's block declared 256).
      if (names->small && names->bytes > 4) {
        refuse("struct '" + label + "': its field-name block is a small data element declaring " +
               std::to_string(names->bytes) + " bytes, more than the 4 it can hold: the file is corrupt");
      }
      const std::uint64_t field_count = *name_length == 0 ? 0 : names->bytes / *name_length;
      if (names->next > end) {
        refuse("struct '" + label + "' declares a field-name block of " + std::to_string(names->bytes) +
               " bytes (" + std::to_string(field_count) + " fields), more than the " +
               std::to_string(end - name_length_tag->next) + " bytes left in its variable: the file is corrupt");
      }
      const double stored = field_count == 0 ? 0.0 : element_count * static_cast<double>(field_count);
      if (!(stored * kTagBytes <= static_cast<double>(end - names->next))) {
        refuse("struct '" + label + "' declares " + std::to_string(field_count) + " fields in " +
               describe_count(element_count) + " elements, more than the " + std::to_string(end - names->next) +
               " bytes left in its variable can hold (each field takes at least 8): the file is corrupt");
      }
      std::vector<std::string> field_names;
      for (std::uint64_t i = 0; i < field_count; ++i) {
        std::string field;
        for (std::uint64_t c = names->data_at + i * *name_length;
             c < names->data_at + (i + 1) * *name_length && c < reader.size(); ++c) {
          if (reader.data()[c] == 0) break;
          field += static_cast<char>(reader.data()[c]);
        }
        field_names.push_back(field);
      }
      children(reader, names->next, end, static_cast<std::uint64_t>(stored), depth, [&](std::uint64_t i) {
        return label + "." + field_names[i % field_names.size()];
      });
    } else if (array_class == kCellClass) {
      if (!(element_count * kTagBytes <= static_cast<double>(end - at))) {
        refuse("cell array '" + label + "' declares " + describe_count(element_count) + " elements, more than the " +
               std::to_string(end - at) + " bytes left in its variable can hold: the file is corrupt");
      }
      children(reader, at, end, static_cast<std::uint64_t>(element_count), depth,
               [&](std::uint64_t i) { return label + "{" + std::to_string(i + 1) + "}"; });
    }
  }

  [[noreturn]] void refuse(const std::string& what) const { throw InputError({path_, 0, 0}, what); }

 private:
  /// The `count` array elements stored from `at` to `end` (fields or cells), each checked.
  template <class NameOf>
  void children(const ElementReader& reader, std::uint64_t at, std::uint64_t end, std::uint64_t count, int depth,
                NameOf name_of) const {
    for (std::uint64_t i = 0; i < count; ++i) {
      const auto child = reader.tag(at);
      if (!child) return;
      if (child->type != kMiMatrix) return;  // libmatio refuses what is not an array
      if (child->next > end) {
        refuse(name_of(i) + " declares " + std::to_string(child->bytes) + " bytes, more than the " +
               std::to_string(end - at) + " left in the variable that holds it: the file is corrupt");
      }
      if (child->bytes > 0) {
        matrix(reader, child->data_at, child->data_at + child->bytes, name_of(i), "", depth + 1);
      }
      at = child->next;
    }
  }

  static std::string variable_name(const ElementReader& reader, const Tag& name, const std::string& fallback) {
    std::string text;
    for (std::uint64_t c = name.data_at; c < name.data_at + name.bytes && c < reader.size(); ++c) {
      if (reader.data()[c] == 0) break;
      text += static_cast<char>(reader.data()[c]);
    }
    return text.empty() ? fallback : text;
  }

  static std::string describe_count(double count) {
    return count < 1e15 ? std::to_string(static_cast<std::uint64_t>(count)) : std::to_string(count);
  }

  const std::string& path_;
};

/// Inflates a compressed variable's bytes, at most `most` of them (the inner element's declared size):
/// what a broken stream yields before its error is kept, as libmatio reads that much too.
std::vector<unsigned char> inflate_prefix(const unsigned char* data, std::size_t size, std::uint64_t most) {
  std::vector<unsigned char> out;
  z_stream stream{};
  if (inflateInit(&stream) != Z_OK) return out;
  stream.next_in = const_cast<unsigned char*>(data);
  stream.avail_in = static_cast<uInt>(size);
  unsigned char chunk[16384];
  while (out.size() < most) {
    stream.next_out = chunk;
    stream.avail_out = sizeof chunk;
    const int status = inflate(&stream, Z_NO_FLUSH);
    out.insert(out.end(), chunk, chunk + (sizeof chunk - stream.avail_out));
    if (status != Z_OK) break;  // the end, or an error: keep what came before
    if (stream.avail_in == 0 && stream.avail_out != 0) break;
  }
  inflateEnd(&stream);
  if (out.size() > most) out.resize(static_cast<std::size_t>(most));
  return out;
}

}  // namespace

std::optional<MatHeader> mat_header(const std::string& contents) {
  if (contents.size() < kHeaderBytes) return std::nullopt;
  const auto* bytes = reinterpret_cast<const unsigned char*>(contents.data());
  const bool as_written = bytes[126] == 'I' && bytes[127] == 'M';
  const bool swapped = bytes[126] == 'M' && bytes[127] == 'I';
  if (!as_written && !swapped) return std::nullopt;
  MatHeader header;
  header.swapped = swapped;
  header.version = as_written ? static_cast<std::uint16_t>(bytes[124] | bytes[125] << 8)
                              : static_cast<std::uint16_t>(bytes[125] | bytes[124] << 8);
  return header;
}

void check_mat_v5_claims(const std::string& path, const std::string& contents) {
  const std::optional<MatHeader> header = mat_header(contents);
  if (!header || header->version != kMatLevel5) return;  // v4 (no header, no structs), or v7.3
  const auto* bytes = reinterpret_cast<const unsigned char*>(contents.data());
  const bool swap = header->swapped;  // this check runs on little-endian x86-64: "IM" needs no swap
  const ClaimCheck check(path);
  const ElementReader file(bytes, contents.size(), swap);

  for (std::uint64_t at = kHeaderBytes; at + kTagBytes <= contents.size();) {
    const auto tag = file.tag(at);
    if (!tag) break;
    if (tag->type == kMiMatrix && tag->bytes > 0) {
      check.matrix(file, tag->data_at, tag->data_at + tag->bytes, "", "the variable at byte " + std::to_string(at), 0);
    } else if (tag->type == kMiCompressed) {
      const std::size_t available = static_cast<std::size_t>(
          std::min<std::uint64_t>(tag->bytes, contents.size() - tag->data_at));
      const std::vector<unsigned char> head = inflate_prefix(bytes + tag->data_at, available, kTagBytes);
      if (head.size() == kTagBytes) {
        const ElementReader inner_head(head.data(), head.size(), swap);
        const auto inner = inner_head.tag(0);
        if (inner && inner->type == kMiMatrix && inner->bytes > 0) {
          if (static_cast<double>(inner->bytes) > kMaxDeflateExpansion * static_cast<double>(tag->bytes)) {
            check.refuse("compressed variable at byte " + std::to_string(at) + " declares " +
                         std::to_string(inner->bytes) + " bytes, more than its " + std::to_string(tag->bytes) +
                         " compressed bytes can inflate to: the file is corrupt");
          }
          const std::vector<unsigned char> element =
              inflate_prefix(bytes + tag->data_at, available, kTagBytes + inner->bytes);
          const ElementReader reader(element.data(), element.size(), swap);
          check.matrix(reader, kTagBytes, kTagBytes + inner->bytes, "",
                       "the compressed variable at byte " + std::to_string(at), 0);
        }
      }
      at = tag->data_at + tag->bytes;  // compressed elements are not padded
      continue;
    }
    at = tag->next;
  }
}

}  // namespace hydroid::data_detail
