#include "ident/data/units.h"

namespace hydroid {

const std::vector<UnitScale>& unit_table() {
  // Exact factors by definition (SI brochure, NIST SP 811); psi = 0.45359237 kg * 9.80665 m/s^2 / (0.0254 m)^2.
  static const std::vector<UnitScale> table = {
      {"Pa", "Pa", 1.0},
      {"kPa", "Pa", 1e3},
      {"bar", "Pa", 1e5},
      {"MPa", "Pa", 1e6},
      {"psi", "Pa", 6894.757293168361},
      {"m", "m", 1.0},
      {"mm", "m", 1e-3},
      {"m/s", "m/s", 1.0},
      {"mm/s", "m/s", 1e-3},
      {"m/s^2", "m/s^2", 1.0},
      {"g", "m/s^2", 9.80665},  // standard gravity, exact by definition
      {"m^3/s", "m^3/s", 1.0},
      {"l/min", "m^3/s", 1e-3 / 60.0},
      {"rad", "rad", 1.0},
      {"deg", "rad", 3.14159265358979323846 / 180.0},
      {"N", "N", 1.0},
      {"kN", "N", 1e3},
      {"s", "s", 1.0},
      {"ms", "s", 1e-3},
      {"Hz", "Hz", 1.0},
      {"kHz", "Hz", 1e3},
      {"V", "V", 1.0},
      {"A", "A", 1.0},
      {"1", "1", 1.0},
      {"-", "1", 1.0},
      {"%", "1", 1e-2},
  };
  return table;
}

const UnitScale* find_unit(const std::string& name) {
  for (const auto& unit : unit_table()) {
    if (unit.name == name) return &unit;
  }
  return nullptr;
}

std::string known_unit_names() {
  std::string out;
  for (const auto& unit : unit_table()) {
    if (!out.empty()) out += ", ";
    out += unit.name;
  }
  return out;
}

const std::vector<StandardSignal>& standard_signals() {
  static const std::vector<StandardSignal> table = {
      {"t", "s", "time, strictly increasing (first CSV column)"},
      {"u", "1", "valve command, normalised to [-1, 1]", true, -1.0, 1.0},
      {"x", "1", "valve spool position, normalised to [-1, 1]", true, -1.0, 1.0},
      {"pS", "Pa", "supply pressure"},
      {"pT", "Pa", "tank (return) pressure"},
      {"pA", "Pa", "pressure in chamber / port A"},
      {"pB", "Pa", "pressure in chamber / port B"},
      {"y", "m", "actuator (piston or table) position"},
      {"v", "m/s", "actuator velocity"},
      {"a", "m/s^2", "actuator acceleration"},
      {"F", "N", "force (load cell or external load)"},
      {"qA", "m^3/s", "volume flow through port A"},
      {"qB", "m^3/s", "volume flow through port B"},
      {"theta", "rad", "joint angle"},
      {"theta_ref", "rad", "joint angle reference"},
  };
  return table;
}

const StandardSignal* find_standard_signal(const std::string& name) {
  for (const auto& signal : standard_signals()) {
    if (signal.name == name) return &signal;
  }
  return nullptr;
}

}  // namespace hydroid
