// Registers the fit kind "frequency": one stage of the paper's appendix (valve V(s), mechanics,
// hydraulics) fitted to an FRF (ident/frequency/frequency_fit.h), not by the time-domain engine.
#include "ident/core/run_failure.h"
#include "ident/fit/fit_kind_registration.h"
#include "ident/frequency/frequency_fit.h"

namespace hydroid::fit {
namespace {

FitKind frequency_kind() {
  FitKind kind;
  kind.description = "appendix stage (valve V(s), mechanics, hydraulics) fitted to an FRF (ident/frequency/frequency_fit.h)";
  kind.not_an_engine_model =
      "\"frequency\" is fitted to FRFs by ident/frequency/frequency_fit.h (hydroid fit dispatches it), not by the "
      "time-domain engine";
  kind.run = [](const FitConfig& config, const FitRunOptions&) {
    frequency::FrequencyFitRun fitted{frequency::setup_frequency_fit(config), {}};
    fitted.outcome = frequency::run_frequency_fit(fitted.setup);
    if (!fitted.outcome.ok) throw RunFailure("fit of " + config.path + " failed: " + fitted.outcome.reason);
    FitRun run;
    run.parameters = frequency::to_parameter_set(fitted.setup, fitted.outcome);
    run.summary = frequency::format_frequency_fit_summary(fitted.setup, fitted.outcome);
    run.warnings = fitted.outcome.warnings;
    run.outcome = std::move(fitted);
    return run;
  };
  return kind;
}

}  // namespace
}  // namespace hydroid::fit

HYDROID_REGISTER_FIT_KIND(frequency, hydroid::fit::frequency_kind())
