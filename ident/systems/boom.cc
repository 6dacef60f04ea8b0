// Registers the `boom` system (models/systems/boom.h) for `hydroid simulate` / `generate`.
#include "ident/simulation/system_adapter.h"
#include "models/systems/boom.h"

HYDROID_REGISTER_SYSTEM(boom, hydroid::BoomSystem,
                        "excavator arm circuit (report): supply, 4/3 valve, hoses, differential cylinder with friction, arm with gravity; open or closed loop")
