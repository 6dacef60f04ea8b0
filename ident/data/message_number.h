#pragma once
// A number as messages and inspect descriptions of ident/data print it: 6 significant digits.

#include <cstdio>
#include <string>

namespace hydroid::data_detail {

inline std::string message_number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

}  // namespace hydroid::data_detail
