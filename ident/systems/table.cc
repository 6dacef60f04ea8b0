// Registers the `table` system (models/systems/table.h) for `hydroid simulate` / `generate`.
#include "ident/simulation/system_adapter.h"
#include "models/systems/table.h"

HYDROID_REGISTER_SYSTEM(table, hydroid::TableSystem,
                        "six-axis shaking table (Plummer 2008): seven actuators, shared accumulator, J and M")
