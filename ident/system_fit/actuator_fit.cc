// The `actuator` system (models/systems/actuator.h) in the system-fit registry: instantiates the
// whole-system fit for it (double and Jet<double, N> RK4, N in kJetWidths).

#include "ident/system_fit/system_fitter.h"
#include "models/systems/actuator.h"

namespace hydroid::system_fit {

bool register_actuator_fit() {
  static const bool registered = register_system_fit<ActuatorSystem>();
  return registered;
}

}  // namespace hydroid::system_fit
