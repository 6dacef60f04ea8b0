#pragma once
// One parameter of a fit as the configuration left it: the model's table row, its start value, free
// or held, its SI bounds and the scale of its solver unit.

#include <string>

#include "ident/fit/fit_model.h"

namespace hydroid::fit {

struct ParameterState {
  FitParameter info;
  double value = 0.0;  ///< SI; start value before the fit
  bool free = false;
  double lower = 0.0, upper = 0.0;  ///< SI bounds (free parameters)
  double scale = 1.0;               ///< solver units: z = value / scale
  std::string pointer;              ///< JSON pointer of its configuration entry ("" = from the table)
};

}  // namespace hydroid::fit
