#pragma once
// Display units of the report: the unit a hydraulics engineer reads a quantity in (pressures in bar,
// lengths in mm, flows in l/min, angles in deg), taken from the one unit table (ident/data/units.h).
// Report data stay SI; tables and plots divide by the factor when they draw.

#include <string>

namespace hydroid::report_detail {

/// display value = SI value / factor.
struct DisplayUnit {
  std::string name;     ///< e.g. "bar"; "-" for dimensionless
  double factor = 1.0;  ///< SI value per display unit, e.g. 1e5 for bar
};

/// The display unit of `si_unit` ("Pa" -> bar, "m" -> mm, "m/s" -> mm/s, "m^3/s" -> l/min,
/// "rad" -> deg; "" or "1" -> "-"); any other unit is shown as it is, with factor 1.
DisplayUnit display_unit(const std::string& si_unit);

/// "label [unit]", the axis label of a plot.
std::string label_with_unit(const std::string& label, const DisplayUnit& unit);

}  // namespace hydroid::report_detail
