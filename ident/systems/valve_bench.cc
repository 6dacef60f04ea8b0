// Registers the `valve_bench` system (models/systems/valve_bench.h) for `hydroid simulate` / `generate`.
#include "ident/simulation/system_adapter.h"
#include "models/systems/valve_bench.h"

HYDROID_REGISTER_SYSTEM(valve_bench, hydroid::ValveBenchSystem,
                        "4/3 valve on a test bench (report valve data 1-5): imposed port pressures, measured x, qA, qB")
