// Real-time factor (simulated seconds per wall second, one thread) of each system with the
// fixed-step RK4 at its default (automatic) step, on a bundled experiment's inputs.
// Targets (issue 4): actuator >= 1000x, boom >= 300x, table >= 100x.

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "ident/data/experiment.h"
#include "ident/params/parameter_set.h"
#include "ident/simulation/simulate_experiment.h"

namespace {

// An experiment holding `duration` s of inputs at `rate` Hz: every input of the default mode a
// 1.7 Hz sine of amplitude 0.3 (valve commands), pressures at constant plausible levels.
hydroid::Experiment sine_inputs(const hydroid::SystemDeclaration& declaration, double duration, double rate) {
  hydroid::Experiment e;
  e.path = "(benchmark input)";
  const std::size_t n = static_cast<std::size_t>(duration * rate) + 1;
  for (std::size_t i = 0; i < n; ++i) e.time.push_back(static_cast<double>(i) / rate);
  e.uniform_sampling = true;
  e.sample_period = 1.0 / rate;
  for (const auto& input : declaration.inputs) {
    hydroid::Signal s;
    s.name = input.name;
    for (double t : e.time) {
      double value = 0.3 * std::sin(2.0 * M_PI * 1.7 * t);
      if (input.name == "pS") value = 2.0e7;
      if (input.name == "pT") value = 5.0e5;
      if (input.name == "theta_ref") value = -1.4 + 0.3 * std::sin(2.0 * M_PI * 0.2 * t);
      s.values.push_back(value);
    }
    e.signals.push_back(s);
  }
  return e;
}

void real_time_factor(benchmark::State& state, const std::string& model, double duration, double rate,
                      const std::string& effect_off = "") {
  const hydroid::SystemEntry* entry = hydroid::find_system(model);
  if (entry == nullptr) {
    state.SkipWithError(("system not registered: " + model).c_str());
    return;
  }
  const hydroid::SystemDeclaration& declaration = entry->declaration();
  // The bundled nominal parameter file (with its effects) where there is one, else the table defaults.
  const std::string nominal = std::string(HYDROID_SOURCE_DIR) + "/datasets/nominal/" + model + ".json";
  hydroid::ParameterSet set =
      std::filesystem::exists(nominal)
          ? hydroid::read_parameter_set(nominal)
          : hydroid::make_parameter_set(model, declaration.parameters.data(), declaration.parameters.size());
  if (!effect_off.empty()) set.effects[effect_off] = false;
  const auto system = hydroid::system_for(set, "");
  const std::vector<double> params = hydroid::flat_parameters(system->declaration(), set, true);
  const hydroid::Experiment input = sine_inputs(system->declaration(), duration, rate);
  hydroid::SimulationOptions options;
  std::string step;
  for (auto _ : state) {
    const hydroid::SimulationResult result = hydroid::simulate_experiment(*system, params, input, options);
    if (!result.report.status.ok) {
      state.SkipWithError(hydroid::describe(result.report).c_str());
      return;
    }
    step = hydroid::describe(result.report);
    benchmark::DoNotOptimize(result.experiment.signals.data());
  }
  state.counters["simulated_s"] = duration;
  state.counters["real_time_factor"] =
      benchmark::Counter(duration, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(step);
}

BENCHMARK_CAPTURE(real_time_factor, actuator, std::string("actuator"), 2.0, 2000.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(real_time_factor, boom, std::string("boom"), 5.0, 1000.0)->Unit(benchmark::kMillisecond);
// The boom without pressure_losses: the line-loss orifices between the hose and chamber volumes
// (laminar-regularised square root, |lambda| ~ 3e4 1/s) are what bound the step of the nominal boom.
BENCHMARK_CAPTURE(real_time_factor, boom_no_pressure_losses, std::string("boom"), 5.0, 1000.0, std::string("pressure_losses"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(real_time_factor, table, std::string("table"), 1.0, 2000.0)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
