#include "ident/core/input_error.h"

#include <cstdio>

namespace hydroid {
namespace {

// Control characters other than line breaks and tabs written as \u00XX: a NUL inside a message (a
// JSON key "a\u0000b") would otherwise end what() early, and other control bytes garble terminals.
std::string printable(const std::string& message) {
  std::string out;
  out.reserve(message.size());
  for (const char c : message) {
    const unsigned char u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\n' && c != '\t') || u == 0x7F) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04X", static_cast<unsigned>(u));
      out += escaped;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

std::string format_location(const SourceLocation& where) {
  std::string out;
  if (!where.file.empty()) out += where.file;
  if (where.line > 0) out += ":" + std::to_string(where.line);
  if (where.line > 0 && where.column > 0) out += ":" + std::to_string(where.column);
  if (!out.empty()) out += ": ";
  return out;
}

InputError::InputError(SourceLocation where, const std::string& what_is_wrong)
    : std::runtime_error(printable(format_location(where) + what_is_wrong)), where_(std::move(where)) {}

InputError::InputError(const std::string& what_is_wrong) : std::runtime_error(printable(what_is_wrong)) {}

}  // namespace hydroid
