#pragma once
// User input that cannot be used (a file, a configuration, a parameter outside its domain).
// The message names where (file, line, column when known), what was expected, and what was found.
// Only apps/ catches it (exit code 2). Control characters but line breaks and tabs print as \u00XX.

#include <stdexcept>
#include <string>

namespace hydroid {

struct SourceLocation {
  std::string file;  ///< path as the user gave it; empty if not from a file
  int line = 0;      ///< 1-based; 0 = unknown
  int column = 0;    ///< 1-based; 0 = unknown
};

class InputError : public std::runtime_error {
 public:
  InputError(SourceLocation where, const std::string& what_is_wrong);
  explicit InputError(const std::string& what_is_wrong);

  const SourceLocation& where() const { return where_; }

 private:
  SourceLocation where_;
};

/// "file:line:column: " (the parts that are known), the prefix every located message starts with.
std::string format_location(const SourceLocation& where);

}  // namespace hydroid
