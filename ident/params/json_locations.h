#pragma once
// Where things are in a JSON text. nlohmann::json keeps no source positions, so messages about a
// value that parsed but is wrong ("expected a number, found string") get their file:line:column
// from this second, light scan of the same text: it maps every JSON pointer ("/parameters/x/value")
// to the byte offset of its value and of its key, and it finds what nlohmann accepts silently
// (duplicate object keys: the last one would win) or reports without a position (a number literal
// that overflows a double).

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ident/core/input_error.h"

namespace hydroid {

struct JsonLocations {
  std::map<std::string, std::size_t> value_offset;  ///< JSON pointer -> byte offset where its value starts
  std::map<std::string, std::size_t> key_offset;    ///< JSON pointer -> byte offset of its key (object members)

  struct Duplicate {
    std::string pointer;        ///< pointer of the member whose key appears twice
    std::size_t first_key = 0;  ///< byte offset of the first occurrence of the key
    std::size_t second_key = 0; ///< byte offset of the repeated key
  };
  std::vector<Duplicate> duplicates;               ///< in text order

  std::optional<std::size_t> non_finite_number;    ///< first number literal that is not finite as a double
};

/// Scans `text`. Meant for text nlohmann has accepted (or rejected only for a number overflow); on
/// malformed input it stops at the first error and returns what it found so far.
JsonLocations scan_json_locations(const std::string& text);

/// Start of the JSON token that contains byte `offset` (a string, number or literal; `offset`
/// itself for punctuation, whitespace or when the text before cannot be tokenised). nlohmann's
/// parse errors point at the last character read, which for "unexpected string literal" is the
/// closing quote; a message is clearer at the token's start.
std::size_t json_token_start(const std::string& text, std::size_t offset);

/// 1-based line and column of byte `offset` in `text` (columns count UTF-8 characters, a tab is one;
/// offset == text.size() is the position after the last character).
SourceLocation location_of_offset(const std::string& text, std::size_t offset, const std::string& file);

/// "/a/b~1c" from {"a", "b/c"}: RFC 6901 escaping of one reference token appended to `parent`.
std::string json_pointer_append(const std::string& parent, const std::string& token);

}  // namespace hydroid
