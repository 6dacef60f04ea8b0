// Registers the fit kind "nominal_flow" (ident/fit/valve_flow_fit.h), fitted by the time-domain engine.
#include "ident/fit/valve_flow_fit.h"
#include "ident/fit/fit_kind_registration.h"

HYDROID_REGISTER_FIT_KIND(nominal_flow, hydroid::fit::engine_fit_kind(
    "nominal flows Qn of the 4/3 valve paths from port flows qA, qB against pressures",
    &hydroid::fit::make_nominal_flow_model))
