#pragma once
// One fit configuration, whatever its "model", run to a parameter set: the dispatch `hydroid fit`
// and `hydroid batch` share, so a batch item and the same configuration fitted alone give the same
// file. "model": "frequency" runs one stage of the paper's appendix on an FRF
// (ident/frequency/frequency_fit.h), "model": "system" the whole-system fit by simulation error
// (ident/system_fit/system_fit.h), any other model the fit engine (ident/fit/fit_engine.h).

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "ident/fit/fit_config.h"
#include "ident/fit/fit_engine.h"
#include "ident/frequency/frequency_fit.h"
#include "ident/params/parameter_set.h"

namespace hydroid::fit {

struct ConfiguredFit {
  ParameterSet parameters;            ///< what the parameter file holds
  std::string summary;                ///< the fit summary `hydroid fit` prints
  std::vector<std::string> warnings;  ///< the fit's warnings (also inside `summary`)

  // What a report is built from: the engine's job and result (engine and system fits) or the
  // frequency stage's setup and outcome (frequency fits, frequency_setup set).
  FitJob job;
  FitResult result;
  std::optional<frequency::FrequencyFitSetup> frequency_setup;
  frequency::FrequencyFitOutcome frequency_outcome;
};

/// Runs `config` (read by read_fit_config). `progress` receives the fit engine's iteration lines
/// (nullptr = none). Throws InputError for configuration and data problems and RunFailure
/// ("fit of CONFIG failed: reason") when the solver does not succeed.
ConfiguredFit run_configured_fit(const FitConfig& config, std::ostream* progress = nullptr);

}  // namespace hydroid::fit
