#pragma once
// Report of a fit of any kind (ident/fit/fit_kind.h): dispatches on the kind's outcome to the
// time-domain (from_fit.h) or frequency-domain (from_frequency_fit.h) report.

#include "ident/fit/fit_kind.h"
#include "ident/report/report_data.h"

namespace hydroid {

/// ReportData of `run`. Throws std::logic_error for an outcome type no report adapter knows
/// (a new fit kind with its own outcome adds its adapter here).
ReportData fit_run_report(const fit::FitRun& run);

}  // namespace hydroid
