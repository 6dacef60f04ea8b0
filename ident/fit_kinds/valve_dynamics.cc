// Registers the fit kind "valve_dynamics" (ident/fit/valve_dynamics_fit.h), fitted by the time-domain engine.
#include "ident/fit/valve_dynamics_fit.h"
#include "ident/fit/fit_kind_registration.h"

HYDROID_REGISTER_FIT_KIND(valve_dynamics, hydroid::fit::engine_fit_kind(
    "spool natural frequency, damping, delay (profiled), slew limit from x against u",
    &hydroid::fit::make_valve_dynamics_model))
