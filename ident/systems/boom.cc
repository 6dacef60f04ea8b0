// Registers the `boom` system (models/systems/boom.h) for `hydroid simulate` / `generate`,
// `fit` and `diagnose` (its one registration).
#include "ident/system_fit/fitted_system_registration.h"
#include "models/systems/boom.h"

HYDROID_REGISTER_FITTED_SYSTEM(boom, hydroid::BoomSystem,
                               "excavator arm circuit (report): supply, 4/3 valve, hoses, differential cylinder with friction, arm with gravity; open or closed loop")
