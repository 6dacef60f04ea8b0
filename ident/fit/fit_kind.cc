#include "ident/fit/fit_kind.h"

#include <algorithm>
#include <map>

#include "ident/core/nearest_name.h"
#include "ident/core/run_failure.h"

namespace hydroid::fit {
namespace {

// Function-local so that registrations from other files' static initialisers find it constructed.
std::map<std::string, FitKind>& kinds() {
  static std::map<std::string, FitKind> registry;
  return registry;
}

}  // namespace

bool register_fit_kind(std::string name, FitKind kind) {
  kind.name = name;
  return kinds().emplace(name, std::move(kind)).second;
}

const FitKind* find_fit_kind(const std::string& name) {
  builtin_fit_kind_anchors();  // links ident/fit_kinds/*.cc, whose initialisers register the kinds
  const auto it = kinds().find(name);
  return it == kinds().end() ? nullptr : &it->second;
}

std::vector<const FitKind*> registered_fit_kinds() {
  builtin_fit_kind_anchors();
  std::vector<const FitKind*> out;
  for (const auto& [name, kind] : kinds()) out.push_back(&kind);
  return out;
}

const FitKind& fit_kind(const std::string& name, const JsonDocument& locator, const std::string& pointer) {
  if (const FitKind* kind = find_fit_kind(name)) return *kind;
  std::vector<std::string> names;
  std::string list;
  for (const FitKind* k : registered_fit_kinds()) {
    names.push_back(k->name);
    list += " " + k->name;
  }
  const std::string near = nearest_name(name, names);
  throw locator.error(pointer, "unknown model \"" + name + "\"" +
                                   (near.empty() ? "" : " (did you mean \"" + near + "\"?)") + "; known:" + list);
}

FitKind engine_fit_kind(std::string description, ModelFactory make_model) {
  FitKind kind;
  kind.description = std::move(description);
  kind.make_model = make_model;
  kind.run = [](const FitConfig& config, const FitRunOptions& options) {
    EngineFitOutcome outcome{prepare_fit(config), {}};
    RunOptions run_options;
    run_options.progress = options.progress;
    run_options.task_runner = options.task_runner;
    outcome.result = run_fit(outcome.job, run_options);
    if (!outcome.result.success) throw RunFailure("fit of " + config.path + " failed: " + outcome.result.message);
    FitRun run;
    run.parameters = to_parameter_set(outcome.job, outcome.result);
    run.summary = format_fit_summary(outcome.job, outcome.result);
    run.warnings = outcome.result.warnings;
    run.outcome = std::move(outcome);
    return run;
  };
  return kind;
}

}  // namespace hydroid::fit
