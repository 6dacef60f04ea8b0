#include "ident/simulation/simulate_experiment.h"

#include <cmath>

#include "ident/core/input_error.h"
#include "ident/core/number_text.h"

namespace hydroid {

std::vector<double> flat_parameters(const SystemDeclaration& declaration, const ParameterSet& set,
                                    bool use_defaults) {
  check_against_table(set, declaration.parameters.data(), declaration.parameters.size());
  std::vector<double> values;
  std::string missing;
  for (const ParameterInfo& row : declaration.parameters) {
    const Parameter* p = set.find(row.name);
    if (p != nullptr) {
      values.push_back(p->value);
    } else {
      values.push_back(row.default_value);
      if (!use_defaults) missing += std::string(missing.empty() ? "" : ", ") + row.name;
    }
  }
  if (!missing.empty()) {
    throw InputError({set.source_path, 0, 0}, "system '" + declaration.name + "' needs parameter(s) " + missing +
                                                  " that the file does not give");
  }
  return values;
}

EffectSet effects_from(const SystemDeclaration& declaration, const std::map<std::string, bool>& effects,
                       const SourceLocation& where) {
  EffectSet set;
  for (const auto& [name, on] : effects) {
    const std::optional<Effect> effect = effect_from_name(name);
    if (!effect) {
      throw InputError(where, "unknown effect '" + name + "'; effects are: " + all_effect_names());
    }
    if (on) set.set(*effect);
  }
  const std::string unsupported = set.unsupported_by(declaration);
  if (!unsupported.empty()) throw InputError(where, unsupported);
  return set;
}

InputTable input_table_from(const SystemDeclaration& declaration, const ModeInfo& mode, const Experiment& experiment) {
  InputTable table;
  table.time = experiment.time;
  for (const PortInfo& port : declaration.inputs) {
    table.names.push_back(port.name);
    table.holds.push_back(experiment.hold_of(port.name));
    bool read = false;
    for (const auto& name : mode.inputs) read = read || name == port.name;
    if (read) {
      table.values.push_back(
          experiment.require(port.name, "system '" + declaration.name + "' (mode " + mode.name + ", input: " +
                                            port.description + ")", port.unit));
    } else {
      table.values.emplace_back();
    }
  }
  const std::string problem = table.Finalize();
  if (!problem.empty()) throw InputError({experiment.path, 0, 0}, problem);
  return table;
}

std::unique_ptr<SimulatedSystem> system_for(const ParameterSet& set, const std::string& mode,
                                            const StructureChoices& structure) {
  const SourceLocation file{set.source_path, 0, 0};
  const SystemEntry& entry = require_system(set.model, file);
  const EffectSet effects = effects_from(entry.declaration(), set.effects, file);
  StructureChoices chosen = set.structure;
  for (const auto& [option, choice] : structure) chosen[option] = choice;
  try {
    return entry.create(effects, mode, chosen);
  } catch (const InputError& e) {
    throw InputError(file, e.what());
  }
}

SimulationResult simulate_experiment(const SimulatedSystem& system, const std::vector<double>& params,
                                     const Experiment& input, const SimulationOptions& options) {
  const SystemDeclaration& declaration = system.declaration();
  if (params.size() != declaration.parameters.size()) {
    throw std::invalid_argument("simulate_experiment: parameter vector of the wrong size");
  }
  const InputTable table = input_table_from(declaration, system.mode(), input);
  Trajectory<double> trajectory;
  SimulationResult result;
  result.report = system.simulate(params.data(), table, input.time, options, &trajectory);

  Experiment& out = result.experiment;
  out.description = "simulated by hydroid (" + declaration.name + ", " + describe(result.report) + ") from " +
                    (input.path.empty() ? std::string("generated inputs") : input.path);
  out.rig = "simulated";
  out.time = trajectory.time;
  out.uniform_sampling = input.uniform_sampling;
  out.sample_period = input.sample_period;
  for (std::size_t j = 0; j < declaration.outputs.size(); ++j) {
    Signal s;
    s.name = declaration.outputs[j].name;
    s.si_unit = declaration.outputs[j].unit;
    s.values = trajectory.output_signal(j);
    out.signals.push_back(std::move(s));
  }
  return result;
}

std::string describe(const SimulationReport& report) {
  if (report.integrator == Integrator::rosenbrock) {
    return "rosenbrock, adaptive, " + std::to_string(report.status.steps) + " steps";
  }
  std::string text = std::string("rk4, ") + (report.automatic_step ? "automatic step " : "step ") +
                     message_number(report.step) + " s (" + std::to_string(report.substeps) + " per sample";
  if (report.automatic_step) {
    text += "; fastest eigenvalue " + message_number(report.fastest_eigenvalue.real());
    if (report.fastest_eigenvalue.imag() != 0.0)
      text += " +- " + message_number(std::abs(report.fastest_eigenvalue.imag())) + "i";
    text += " 1/s";
  }
  return text + ")";
}

}  // namespace hydroid
