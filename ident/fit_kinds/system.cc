// Registers the fit kind "system": a whole system (ident/systems/*.cc) fitted by simulation error
// (ident/system_fit/system_fit.h), single or multiple shooting.
#include "ident/core/run_failure.h"
#include "ident/fit/fit_kind_registration.h"
#include "ident/system_fit/system_fit.h"

namespace hydroid::fit {
namespace {

// The engine's adapter of the configured system (prepare_fit on a "system" configuration).
std::unique_ptr<FitModel> make_system_model(const nlohmann::json& options, const JsonDocument& locator,
                                            const std::string& options_pointer) {
  const system_fit::SystemFitOptions o = system_fit::parse_system_fit_options(options, locator, options_pointer);
  const system_fit::SystemFitEntry* entry = system_fit::find_system_fit(o.system);
  if (entry == nullptr)
    throw locator.error(options_pointer + "/system", "unknown system \"" + o.system +
                                                         "\" for a system fit; registered: " +
                                                         system_fit::registered_system_fit_names());
  return entry->make_model(o);
}

FitKind system_kind() {
  FitKind kind;
  kind.description = "whole system (boom, actuator) by simulation error: any declared parameters free (ident/system_fit)";
  kind.make_model = &make_system_model;
  kind.run = [](const FitConfig& config, const FitRunOptions&) {
    system_fit::SystemFitOutcome outcome = system_fit::run_system_fit(system_fit::setup_from_config(config));
    if (!outcome.result.success) throw RunFailure("fit of " + config.path + " failed: " + outcome.result.message);
    FitRun run;
    run.parameters = system_fit::to_parameter_set(outcome);
    run.summary = system_fit::format_system_fit_summary(outcome);
    run.warnings = outcome.result.warnings;
    run.outcome = EngineFitOutcome{std::move(outcome.job), std::move(outcome.result)};
    return run;
  };
  return kind;
}

}  // namespace
}  // namespace hydroid::fit

HYDROID_REGISTER_FIT_KIND(system, hydroid::fit::system_kind())
