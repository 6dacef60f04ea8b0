#pragma once
// A number as messages, summaries and report tables print it: a given count of significant digits
// (printf's %.*g), 6 unless the place needs fewer. The one definition: messages of ident/data,
// simulation notes and the HTML report's tables use it.

#include <string>

namespace hydroid {

/// `value` with `significant_digits` significant digits as printf's %.*g writes it ("0.001",
/// "1.5e+06", "nan", "inf"); significant_digits in [1, 17].
std::string message_number(double value, int significant_digits = 6);

}  // namespace hydroid
