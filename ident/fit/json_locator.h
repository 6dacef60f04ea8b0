#pragma once
// Positions of the values of a JSON text, so configuration errors can name file:line:column and the
// JSON pointer of what is wrong (nlohmann::json keeps no positions).

#include <map>
#include <string>
#include <utility>

#include "ident/core/input_error.h"

namespace hydroid::fit {

class JsonLocator {
 public:
  JsonLocator() = default;
  /// Scans `text` (already known to be valid JSON) and records where each value starts.
  JsonLocator(const std::string& text, std::string file);

  /// Location of the value at `pointer` ("" = root, "/free/static_force/lower"); the nearest
  /// recorded ancestor when the pointer names something absent (e.g. a missing key).
  SourceLocation at(const std::string& pointer) const;

  /// InputError "file:line:col: at POINTER: message".
  InputError error(const std::string& pointer, const std::string& message) const;

  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::map<std::string, std::pair<int, int>> positions_;
};

/// JSON pointer of `key` below `parent` (escapes '~' and '/').
std::string json_pointer(const std::string& parent, const std::string& key);
std::string json_pointer(const std::string& parent, std::size_t index);

/// Line and column (1-based) of byte offset `offset` in `text`.
std::pair<int, int> line_column(const std::string& text, std::size_t offset);

}  // namespace hydroid::fit
