#include "ident/core/input_error.h"

namespace hydroid {

std::string format_location(const SourceLocation& where) {
  std::string out;
  if (!where.file.empty()) out += where.file;
  if (where.line > 0) out += ":" + std::to_string(where.line);
  if (where.line > 0 && where.column > 0) out += ":" + std::to_string(where.column);
  if (!out.empty()) out += ": ";
  return out;
}

InputError::InputError(SourceLocation where, const std::string& what_is_wrong)
    : std::runtime_error(format_location(where) + what_is_wrong), where_(std::move(where)) {}

InputError::InputError(const std::string& what_is_wrong) : std::runtime_error(what_is_wrong) {}

}  // namespace hydroid
