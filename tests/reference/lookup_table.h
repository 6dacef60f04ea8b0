#pragma once
// One-dimensional look-up table with linear interpolation between its breakpoints and linear
// extrapolation beyond the end segments: the default of a Simulink 1-D Lookup Table
// ("Interpolation: Linear point-slope, Extrapolation: Linear"), which is what the excavator report's
// valve model uses for its relative openings. (hydroid interpolates the same points with a monotone
// cubic, models/valve/opening_table.h.)

#include <string>
#include <vector>

namespace hydroid::reference {

class LinearLookupTable {
 public:
  LinearLookupTable() = default;
  /// breakpoints strictly increasing (>= 2), one value per breakpoint; throws std::invalid_argument.
  LinearLookupTable(std::vector<double> breakpoints, std::vector<double> values);

  double operator()(double x) const;
  double min_value() const { return min_; }
  double max_value() const { return max_; }

 private:
  std::vector<double> x_, y_;
  double min_ = 0.0, max_ = 0.0;
};

}  // namespace hydroid::reference
