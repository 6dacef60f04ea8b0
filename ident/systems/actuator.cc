// Registers the `actuator` system (models/systems/actuator.h) for `hydroid simulate` / `generate`,
// `fit` and `diagnose` (its one registration).
#include "ident/system_fit/fitted_system_registration.h"
#include "models/systems/actuator.h"

HYDROID_REGISTER_FITTED_SYSTEM(actuator, hydroid::ActuatorSystem,
                               "one shaking-table actuator (Plummer 2008): servovalve, losses, cylinder, accumulator, compliance")
