#pragma once
// The one way hydroid reads a JSON file (parameter files, fit configurations, dataset sidecars,
// generate specs): parse with located errors, and keep where every value is.
//
// nlohmann::json keeps no source positions, so a light scan of the same text, done first, records
// the line and column of every value and every object key, and finds what nlohmann reports without
// a position (a number literal beyond the range of a double), accepts silently (a repeated object
// key: the last one would win) or cannot survive (objects and arrays nested so deep that the
// recursive copies, dumps and readers downstream overflow the stack). The scan is iterative and
// linear in the text; the nesting limit is enforced before any recursive processing starts.
//
// Lines and columns are 1-based; columns count UTF-8 characters (a tab is one character), the rule
// of every hydroid message (docs/data.md).

#include <cstddef>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ident/core/input_error.h"

namespace hydroid {

/// Deepest nesting of objects and arrays a hydroid JSON file may have (the root container is level
/// 1). The deepest bundled file nests 7 levels; the limit keeps recursion over a parsed value (copy,
/// dump, a recursive reader such as a generate spec's "sum" terms) far from the stack's limit.
constexpr int kMaxJsonNesting = 256;

/// What is read, for messages.
struct JsonFileKind {
  std::string name;  ///< "parameter file", "fit configuration", "sidecar", "generate spec"
  /// Object pointer -> what its members are, for duplicate-key messages ("/parameters" ->
  /// "parameter" gives "duplicate parameter 'x'"); other objects say "duplicate key \"x\"".
  std::map<std::string, std::string> member_nouns;
};

/// Where the values of one JSON text are. Copies share the (immutable) index.
class JsonDocument {
 public:
  /// No text (a value built in memory): every location is {"", 0, 0}.
  JsonDocument() = default;
  /// No text, but a file to name in messages: every location is {file, 0, 0}.
  explicit JsonDocument(std::string file);

  /// Scans `text` (not parsed yet; see parse_json). Positions of a malformed text are kept up to the
  /// first syntax error.
  JsonDocument(const std::string& text, std::string file);

  const std::string& file() const { return file_; }
  bool has_text() const { return index_ != nullptr; }

  /// Start of the value at JSON pointer `pointer` ("" = root, "/free/static_force/lower"); the
  /// nearest recorded ancestor when the pointer names something absent (e.g. a missing key);
  /// {file, 0, 0} without text.
  SourceLocation at(const std::string& pointer) const;
  /// The key of the object member at `pointer`; at(pointer) when it is not a member.
  SourceLocation key_at(const std::string& pointer) const;
  /// True when `pointer` names a value of the text itself (not an ancestor's fallback).
  bool contains(const std::string& pointer) const;

  /// InputError "file:line:column: at POINTER: message" (at(pointer)).
  InputError error(const std::string& pointer, const std::string& message) const;

  /// Throws error(pointer, "expected an object ...") unless `value` (the value at `pointer`) is an
  /// object, and error at the first member whose key is not in `allowed`: "unknown key \"k\" (did you
  /// mean \"near\"?); expected one of: a b c".
  void require_known_keys(const nlohmann::json& value, const std::string& pointer,
                          const std::vector<std::string>& allowed) const;

  struct DuplicateKey {
    std::string pointer;   ///< the member whose key appears twice
    std::string key;
    SourceLocation first;  ///< of the first occurrence's key
    SourceLocation second; ///< of the repeated key
  };
  /// Repeated object keys, in text order.
  const std::vector<DuplicateKey>& duplicate_keys() const;

  /// Location of byte `offset` of `text`, the text this document was made from.
  SourceLocation location_of_offset(const std::string& text, std::size_t offset) const;

 private:
  struct Index;
  friend struct JsonScanner;
  friend struct JsonParser;
  std::string file_;
  std::shared_ptr<const Index> index_;
};

/// A parsed JSON text and its locations.
template <typename Json>
struct ParsedJson {
  Json value;
  JsonDocument document;
};

/// Parses `text`, the contents of `file`. Throws InputError at file:line:column for
///  - nesting deeper than kMaxJsonNesting (before nlohmann builds anything),
///  - invalid JSON ("<kind> is not valid JSON: <what was expected>", at the offending token),
///  - a number beyond the range of a double (at the literal),
///  - a repeated object key (at the second occurrence, naming the first).
ParsedJson<nlohmann::json> parse_json(const std::string& text, const std::string& file, const JsonFileKind& kind);
ParsedJson<nlohmann::ordered_json> parse_ordered_json(const std::string& text, const std::string& file,
                                                      const JsonFileKind& kind);

/// "/a/b~1c" from ("/a", "b/c"): RFC 6901 escaping of one reference token appended to `parent`.
std::string json_pointer(const std::string& parent, const std::string& key);
/// "/a/3" from ("/a", 3).
std::string json_pointer(const std::string& parent, std::size_t index);

}  // namespace hydroid
