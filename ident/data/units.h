#pragma once
// The one table of unit scales used at the data boundary (CSV/.mat sidecars, --unit flags).
// A value v given in unit U is converted to SI as  v_SI = v * U.factor . Only pure scales are
// supported (no offsets such as degrees Celsius). Every unit knows its SI unit, which doubles as its
// dimension: a unit may be given for a standard signal only if both have the same SI unit.
//
// The table also lists the standard signal names of the data contract with their SI unit.

#include <string>
#include <vector>

namespace hydroid {

struct UnitScale {
  std::string name;     ///< as written in a sidecar or on the command line, e.g. "bar"
  std::string si_unit;  ///< the SI unit it converts to, e.g. "Pa"; "1" = dimensionless
  double factor;        ///< SI value per unit, e.g. 1e5 for bar
};

/// All known units, SI units first within each dimension.
const std::vector<UnitScale>& unit_table();

/// The unit named `name` (exact, case-sensitive: "mm" is not "Mm"), or nullptr.
const UnitScale* find_unit(const std::string& name);

/// Comma-separated list of the known unit names (for error messages).
std::string known_unit_names();

struct StandardSignal {
  std::string name;         ///< e.g. "pA"
  std::string si_unit;      ///< e.g. "Pa"; "1" = dimensionless
  std::string description;  ///< e.g. "pressure in chamber A"
  bool bounded = false;     ///< the contract fixes a range (u, x: normalised to [-1, 1])
  double lower = 0.0;       ///< range, SI; only if bounded
  double upper = 0.0;
};

/// The standard signal names of the data contract (README "Data contract").
const std::vector<StandardSignal>& standard_signals();

/// The standard signal named `name`, or nullptr (other columns are allowed, just not standard).
const StandardSignal* find_standard_signal(const std::string& name);

}  // namespace hydroid
