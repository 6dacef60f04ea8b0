#pragma once
// One row of a component's or system's parameter table. The table is written once, next to the
// parameter struct it describes; parameter files, solver bounds and scaling, --help and error
// messages all read it instead of repeating names, units or limits.

namespace hydroid {

struct ParameterInfo {
  const char* name;         ///< identifier used in files and configurations, e.g. "bulk_modulus"
  const char* symbol;       ///< notation of the source, e.g. "B"
  const char* unit;         ///< SI unit of the value, e.g. "Pa"
  double default_value;     ///< SI; a start value for fits, or the fixed constant
  double lower;             ///< lower end of the physical domain / default fit bound, SI
  double upper;             ///< upper end of the physical domain / default fit bound, SI
  double scale;             ///< typical magnitude, for solver scaling (> 0)
  const char* source;       ///< where the value and law come from: "paper eq. (12)", "report §Hoses", "assumed"
  const char* description;  ///< one line for --help and reports
};

}  // namespace hydroid
