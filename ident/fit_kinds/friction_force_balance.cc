// Registers the fit kind "friction_force_balance" (ident/fit/friction_fit.h), fitted by the time-domain engine.
#include "ident/fit/friction_fit.h"
#include "ident/fit/fit_kind_registration.h"

HYDROID_REGISTER_FIT_KIND(friction_force_balance, hydroid::fit::engine_fit_kind(
    "Stribeck friction (symmetric/asymmetric) from F_h - m a - F_load against v",
    &hydroid::fit::make_friction_force_balance))
