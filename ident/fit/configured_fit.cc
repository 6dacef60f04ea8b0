#include "ident/fit/configured_fit.h"

#include <utility>

#include "ident/core/run_failure.h"
#include "ident/system_fit/system_fit.h"

namespace hydroid::fit {

ConfiguredFit run_configured_fit(const FitConfig& config, std::ostream* progress) {
  ConfiguredFit out;
  if (config.model == "frequency") {
    // Frequency-domain stage (valve, mechanical, hydraulic): linear LS answer, then the refinement.
    out.frequency_setup = frequency::setup_frequency_fit(config);
    out.frequency_outcome = frequency::run_frequency_fit(*out.frequency_setup);
    if (!out.frequency_outcome.ok) throw RunFailure("fit of " + config.path + " failed: " + out.frequency_outcome.reason);
    out.parameters = frequency::to_parameter_set(*out.frequency_setup, out.frequency_outcome);
    out.summary = frequency::format_frequency_fit_summary(*out.frequency_setup, out.frequency_outcome);
    return out;
  }
  if (config.model == "system") {
    // Whole-system fit by simulation error (ident/system_fit): method, step and cost lines come first.
    system_fit::SystemFitOutcome outcome = system_fit::run_system_fit(system_fit::setup_from_config(config));
    if (!outcome.result.success) throw RunFailure("fit of " + config.path + " failed: " + outcome.result.message);
    out.parameters = system_fit::to_parameter_set(outcome);
    out.summary = system_fit::format_system_fit_summary(outcome);
    out.job = std::move(outcome.job);
    out.result = std::move(outcome.result);
  } else {
    out.job = prepare_fit(config);
    RunOptions options;
    options.progress = progress;
    out.result = run_fit(out.job, options);
    if (!out.result.success) throw RunFailure("fit of " + config.path + " failed: " + out.result.message);
    out.parameters = to_parameter_set(out.job, out.result);
    out.summary = format_fit_summary(out.job, out.result);
  }
  out.warnings = out.result.warnings;
  return out;
}

}  // namespace hydroid::fit
