// Registers the fit kind "opening_table" (ident/fit/valve_flow_fit.h), fitted by the time-domain engine.
#include "ident/fit/valve_flow_fit.h"
#include "ident/fit/fit_kind_registration.h"

HYDROID_REGISTER_FIT_KIND(opening_table, hydroid::fit::engine_fit_kind(
    "monotone relative-opening table of one valve path from flow against spool position",
    &hydroid::fit::make_opening_table_model))
