#pragma once
// SI unit strings as parameter tables write them ("Pa", "m^3/s", "N s/m", "m^3/(s·Pa^0.5)", "-"),
// parsed into symbols with rational exponents so that spellings of one unit compare equal and can
// be rewritten for other tools (Modelica's "m3/s", "N.s/m"). Units are never converted here: "bar"
// stays the symbol "bar", different from "Pa".
//
// Grammar (whitespace between factors multiplies):
//   unit    := "" | "-" | product
//   product := factor { ("*" | "·" | "⋅" | "." | " " | "/") factor }   ("/" divides the next factor
//              only, read left to right: "kg/m s" is kg·s/m; write "kg/(m s)" for kg/(m·s))
//   factor  := ( symbol | "1" | "(" product ")" ) [ exponent ]
//   symbol  := letters (ASCII, "µ", "Ω")
//   exponent:= "^" number | "^(" number [ "/" integer ] ")" | integer directly after a symbol
//              ("m3", "s-1") | "²" | "³";   number := [+|-] digits [ "." digits ]

#include <optional>
#include <string>
#include <vector>

namespace hydroid {

struct UnitFactor {
  std::string symbol;   ///< "m", "Pa", "rad", ...
  long numerator = 1;   ///< exponent numerator/denominator, reduced, denominator > 0, never 0
  long denominator = 1;
};

/// Factors in order of first appearance with equal symbols combined (exponent 0 dropped; an empty
/// list is dimensionless). std::nullopt when `unit` does not follow the grammar above.
std::optional<std::vector<UnitFactor>> parse_unit(const std::string& unit);

/// True when both parse to the same symbols and exponents (in any order), or, if either does not
/// parse, when the strings are identical. "N s/m" == "N·s/m" == "N*s*m^-1"; "-" == "1" == "".
bool same_unit(const std::string& a, const std::string& b);

/// The unit in Modelica's unit syntax (Modelica Language Specification §19.1: factors joined by
/// ".", integer exponents written directly after the symbol, one "/"): "m^3/s" -> "m3/s",
/// "N s/m" -> "N.s/m", "-" -> "1", "1/s" -> "1/s", "m^3/(s Pa)" -> "m3/(s.Pa)". std::nullopt when
/// Modelica cannot express it (a non-integer exponent such as Pa^0.5) or it does not parse.
std::optional<std::string> modelica_unit(const std::string& unit);

}  // namespace hydroid
