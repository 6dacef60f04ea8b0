#include "ident/core/number_text.h"

#include <cstdio>

namespace hydroid {

std::string message_number(double value, int significant_digits) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", significant_digits, value);
  return buffer;
}

}  // namespace hydroid
