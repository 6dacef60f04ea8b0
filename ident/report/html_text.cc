#include "ident/report/html_text.h"

#include <cmath>
#include <cstdio>

#include "ident/core/number_text.h"
#include "ident/report/html_report.h"

namespace hydroid {
namespace report_detail {

std::string table_number(double v, int significant_digits) {
  if (!std::isfinite(v)) return "&ndash;";
  return message_number(v, significant_digits);
}

std::string table_fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "&ndash;";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

}  // namespace report_detail

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace hydroid
