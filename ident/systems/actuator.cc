// Registers the `actuator` system (models/systems/actuator.h) for `hydroid simulate` / `generate`.
#include "ident/simulation/system_adapter.h"
#include "models/systems/actuator.h"

HYDROID_REGISTER_SYSTEM(actuator, hydroid::ActuatorSystem,
                        "one shaking-table actuator (Plummer 2008): servovalve, losses, cylinder, accumulator, compliance")
