#include "ident/report/display_unit.h"

#include <map>

#include "ident/data/units.h"

namespace hydroid::report_detail {

DisplayUnit display_unit(const std::string& si_unit) {
  static const std::map<std::string, std::string> preferred = {
      {"Pa", "bar"}, {"m", "mm"}, {"m/s", "mm/s"}, {"m^3/s", "l/min"}, {"rad", "deg"}};
  const auto it = preferred.find(si_unit);
  if (it != preferred.end()) {
    const UnitScale* unit = find_unit(it->second);
    if (unit != nullptr && unit->si_unit == si_unit) return {unit->name, unit->factor};
  }
  if (si_unit.empty() || si_unit == "1") return {"-", 1.0};
  return {si_unit, 1.0};
}

std::string label_with_unit(const std::string& label, const DisplayUnit& unit) {
  return label + " [" + unit.name + "]";
}

}  // namespace hydroid::report_detail
