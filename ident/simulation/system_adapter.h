#pragma once
// The bridge from a concrete system type S (models/system/system.h concept) to the type-erased
// registry (system_registry.h): SystemAdapter<S> and HYDROID_REGISTER_SYSTEM.

#include <memory>
#include <string>
#include <utility>

#include "ident/core/input_error.h"
#include "ident/simulation/rosenbrock.h"
#include "ident/simulation/simulation_templates.h"
#include "ident/simulation/step_choice.h"
#include "ident/simulation/system_registry.h"
#include "models/system/rk4.h"
#include "models/system/system.h"

namespace hydroid {

template <typename S>
class SystemAdapter final : public SimulatedSystem {
 public:
  /// Throws InputError for an effect S does not support, a mode or a structure option / choice it
  /// does not have.
  SystemAdapter(const EffectSet& effects, const std::string& mode, const StructureChoices& structure = {});

  const SystemDeclaration& declaration() const override { return S::declaration(); }
  const EffectSet& effects() const override { return effects_; }
  const ModeInfo& mode() const override { return mode_; }
  const StructureChoices& structure() const override { return structure_; }
  const S& system() const { return system_; }

  SimulationReport simulate(const double* params, const InputTable& inputs, const std::vector<double>& times,
                            const SimulationOptions& options, Trajectory<double>* out,
                            const double* initial_state) const override;
  StepChoice choose_step(const double* params, const InputTable& inputs, double sample_period,
                         const StepChoiceOptions& options) const override {
    return choose_rk4_step(system_, params, inputs, sample_period, options);
  }

 private:
  static ModeInfo checked_mode(const EffectSet& effects, const std::string& mode, const StructureChoices& structure);
  EffectSet effects_;
  ModeInfo mode_;
  StructureChoices structure_;
  S system_;
};

/// Registers S under S::declaration().name.
template <typename S>
bool register_system_type(const std::string& summary) {
  static_assert(check_system<S>());
  SystemEntry entry;
  entry.name = S::declaration().name;
  entry.summary = summary;
  entry.declaration = &S::declaration;
  entry.create = [](const EffectSet& effects, const std::string& mode,
                    const StructureChoices& structure) -> std::unique_ptr<SimulatedSystem> {
    return std::make_unique<SystemAdapter<S>>(effects, mode, structure);
  };
  return register_system(std::move(entry));
}

// ---------------------------------------------------------------------------------------------
// Implementation
// ---------------------------------------------------------------------------------------------

template <typename S>
ModeInfo SystemAdapter<S>::checked_mode(const EffectSet& effects, const std::string& mode,
                                        const StructureChoices& structure) {
  const SystemDeclaration& d = S::declaration();
  const std::string unsupported = effects.unsupported_by(d);
  if (!unsupported.empty()) throw InputError(unsupported);
  if (const std::string bad = d.structure_problem(structure); !bad.empty()) throw InputError(bad);
  try {
    return d.mode(mode);
  } catch (const std::out_of_range& e) {
    throw InputError(e.what());
  }
}

template <typename S>
SystemAdapter<S>::SystemAdapter(const EffectSet& effects, const std::string& mode, const StructureChoices& structure)
    : effects_(effects),
      mode_(checked_mode(effects, mode, structure)),
      structure_(S::declaration().resolved_structure(structure)),
      system_(make_system<S>(effects, mode, structure)) {}

template <typename S>
SimulationReport SystemAdapter<S>::simulate(const double* params, const InputTable& inputs,
                                            const std::vector<double>& times, const SimulationOptions& options,
                                            Trajectory<double>* out, const double* initial_state) const {
  SimulationReport report;
  report.integrator = options.integrator;
  const std::string invalid = options.Validate();
  if (!invalid.empty()) {
    report.status.ok = false;
    report.status.message = invalid;
    return report;
  }
  if (options.integrator == Integrator::rosenbrock) {
    RosenbrockOptions r = options.rosenbrock;
    r.divergence_factor = options.divergence_factor;
    r.record_states = options.record_states;
    report.status = simulate_rosenbrock(system_, params, inputs, times, r, out, initial_state);
    return report;
  }
  const double mean_interval =
      times.size() >= 2 ? (times.back() - times.front()) / static_cast<double>(times.size() - 1) : 0.0;
  Rk4Options r;
  r.divergence_factor = options.divergence_factor;
  r.record_states = options.record_states;
  r.max_step = options.step;
  if (options.step == 0.0 && mean_interval > 0.0) {
    const StepChoice choice =
        choose_rk4_step(system_, params, inputs, mean_interval, options.step_choice, initial_state);
    report.automatic_step = true;
    report.fastest_eigenvalue = choice.fastest_eigenvalue;
    r.max_step = std::isfinite(choice.stable_step) ? choice.stable_step : 0.0;
    if (options.step_choice.max_step > 0.0 && (r.max_step == 0.0 || options.step_choice.max_step < r.max_step))
      r.max_step = options.step_choice.max_step;
  }
  report.substeps = mean_interval > 0.0 ? rk4_substeps(mean_interval, r.max_step) : 1;
  report.step = mean_interval / report.substeps;
  report.status = simulate_rk4(system_, params, InputSource<double>(inputs), times, r, out, initial_state);
  return report;
}

}  // namespace hydroid

/// Registers system type `Type` under its declaration's name; `id` is a C++ identifier naming the
/// anchor symbol that the generated builtin_systems.cc references: the registration file's name
/// (see system_registry.h).
/// The registration file also compiles Type's simulation templates (simulation_templates.h).
#define HYDROID_REGISTER_SYSTEM(id, Type, summary)                         \
  namespace hydroid {                                                      \
  HYDROID_SIMULATION_TEMPLATES(template, Type)                             \
  }                                                                        \
  namespace hydroid::system_anchors {                                      \
  extern const bool id;                                                    \
  const bool id = ::hydroid::register_system_type<Type>(summary);          \
  }
