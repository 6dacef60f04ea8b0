#pragma once
// Text inside the report's HTML: numbers in table cells. (html_escape, for any user text, is public:
// ident/report/html_report.h.)

#include <string>

namespace hydroid::report_detail {

/// A table cell's number with `significant_digits` significant digits (message_number,
/// ident/core/number_text.h); "&ndash;" for non-finite.
std::string table_number(double v, int significant_digits = 6);

/// A table cell's number with `decimals` digits after the point (fit %, correlations); "&ndash;" for
/// non-finite.
std::string table_fixed(double v, int decimals);

}  // namespace hydroid::report_detail
