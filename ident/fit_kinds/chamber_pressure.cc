// Registers the fit kind "chamber_pressure" (ident/fit/chamber_pressure_fit.h), fitted by the time-domain engine.
#include "ident/fit/chamber_pressure_fit.h"
#include "ident/fit/fit_kind_registration.h"

HYDROID_REGISTER_FIT_KIND(chamber_pressure, hydroid::fit::engine_fit_kind(
    "bulk modulus, leakage Cl, bleed Cb, valve null leakage from chamber-pressure time data",
    &hydroid::fit::make_chamber_pressure_model))
