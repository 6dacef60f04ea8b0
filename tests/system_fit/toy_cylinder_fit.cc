// The toy cylinder's fit entry and its simulation and fit templates, instantiated here once (see
// toy_cylinder.h).
#include "ident/system_fit/system_fitter.h"
#include "tests/system_fit/toy_cylinder.h"

namespace hydroid::testing {

bool register_toy_cylinder_fit() {
  static const bool registered = system_fit::register_system_fit<ToyCylinder>();
  return registered;
}

}  // namespace hydroid::testing

namespace hydroid {
HYDROID_SIMULATION_TEMPLATES(template, testing::ToyCylinder)
HYDROID_FIT_TEMPLATES(template, testing::ToyCylinder)
}  // namespace hydroid
