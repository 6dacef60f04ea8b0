#pragma once
// Report of a time-domain fit (ident/fit/fit_engine.h; the whole-system fit fills the same FitJob
// and FitResult): what `hydroid fit --report` shows. The fit knows nothing of reports.

#include <string>

#include "ident/fit/fit_engine.h"
#include "ident/params/parameter_set.h"
#include "ident/report/report_data.h"

namespace hydroid {

/// ReportData of kind kFit: `summary`, the parameters of `set` (to_parameter_set of the result),
/// the correlation matrix of the free parameters, measured against simulated for every fitted
/// signal of every estimation and validation experiment with its residual correlations
/// (add_comparison, ident/report/report_builder.h), and the data files and configuration of `set`.
ReportData fit_report(const fit::FitJob& job, const fit::FitResult& result, const ParameterSet& set,
                      const std::string& summary);

}  // namespace hydroid
