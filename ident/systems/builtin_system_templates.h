#pragma once
// The built-in systems' simulation and fit templates, compiled once in ident/systems/NAME.cc (by
// their registration): include this, not only the system's header, where a built-in system is
// simulated with simulate_rk4 / simulate_rosenbrock or fitted through its templates, and the file
// links those instead of compiling its own. A new system adds its line here.

#include "ident/simulation/simulation_templates.h"
#include "ident/system_fit/fit_templates.h"
#include "models/systems/actuator.h"
#include "models/systems/boom.h"
#include "models/systems/table.h"
#include "models/systems/valve_bench.h"

namespace hydroid {
HYDROID_SIMULATION_TEMPLATES(extern template, ActuatorSystem)
HYDROID_SIMULATION_TEMPLATES(extern template, BoomSystem)
HYDROID_SIMULATION_TEMPLATES(extern template, TableSystem)
HYDROID_SIMULATION_TEMPLATES(extern template, ValveBenchSystem)
HYDROID_FIT_TEMPLATES(extern template, ActuatorSystem)
HYDROID_FIT_TEMPLATES(extern template, BoomSystem)
}  // namespace hydroid
