#pragma once
// Report of a frequency-domain fit stage (ident/frequency/frequency_fit.h): what
// `hydroid fit --report` shows for "model": "frequency". The fit knows nothing of reports.

#include <string>

#include "ident/frequency/frequency_fit.h"
#include "ident/params/parameter_set.h"
#include "ident/report/report_data.h"

namespace hydroid {

/// ReportData of kind kFrequency: `summary`, the parameters of `set` (to_parameter_set of the
/// outcome), one Bode comparison of the measured FRF (with coherence) against the fitted model's,
/// and the data files and configuration of `set` as provenance.
ReportData frequency_fit_report(const frequency::FrequencyFitSetup& setup,
                                const frequency::FrequencyFitOutcome& outcome, const ParameterSet& set,
                                const std::string& summary);

}  // namespace hydroid
