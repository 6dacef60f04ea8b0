// Whole-system fit benchmarks (ident/system_fit): one fit per benchmark run.
//   BM_ActuatorFit  9 parameters + 1 sensor offset of `actuator`, 10 s of 2 kHz data (20001 samples, 5 signals)
//   BM_BoomFit      8 parameters of `boom` (open loop, measured pS), 20 s of 1 kHz data (20001 samples, 3 signals)
// Data: Rosenbrock reference at the declared defaults + seeded sensor noise (generated once, not timed).
// Starts off by factors 0.5-2. Printed per fit: wall time, solver iterations, model evaluations
// (residual-only double simulations and Jacobian Jet simulations), the cost of one Jacobian relative
// to one double simulation, bytes of Jet trajectory per sample, the method and step chosen.
//
//   build-x/bench/bench_system_fit [--benchmark_filter=Boom]

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>

#include "ident/system_fit/system_fit.h"
#include "models/systems/actuator.h"
#include "models/systems/boom.h"
#include "tests/testing/fit_data.h"

namespace hs = hydroid::system_fit;
using hydroid::ActuatorSystem;
using hydroid::BoomSystem;
using hydroid::Effect;
using hydroid::EffectSet;

namespace {

template <typename S>
std::vector<double> defaults() {
  std::vector<double> p;
  for (const auto& row : S::declaration().parameters) p.push_back(row.default_value);
  return p;
}

template <typename S>
void add_free(hs::SystemFitSetup& s, const std::string& name, double factor) {
  const auto& row = S::declaration().parameters[S::declaration().parameter_index(name)];
  hydroid::fit::ParameterSpec p;
  p.name = name;
  p.free = true;
  p.start = row.default_value * factor;
  p.lower = row.default_value / 3.0;
  p.upper = row.default_value * 3.0;
  s.parameters.push_back(p);
}

void report(benchmark::State& state, const hs::SystemFitOutcome& o, std::size_t samples) {
  const hs::SystemFitReport& r = o.report;
  state.counters["wall_s"] = r.wall_seconds;
  state.counters["iterations"] = r.iterations;
  state.counters["double_sims"] = static_cast<double>(r.double_simulations);
  state.counters["jet_sims"] = static_cast<double>(r.jet_simulations);
  state.counters["jac_over_sim"] = r.jacobian_cost_ratio;
  state.counters["bytes_per_sample"] = r.bytes_per_sample;
  state.counters["jet_width"] = r.jet_width;
  std::printf("%s: %s (%s); step %.3g s (%d/sample); %d iterations; %ld residual-only + %ld Jacobian block "
              "evaluations; Jacobian = %.2f x one double simulation (Jet<double, %d>, %d pass); %.0f bytes/sample "
              "over %zu samples; wall %.2f s; success %d, cost %.6g -> %.6g\n",
              o.job.model->parameter_set_model().c_str(), hs::method_name(r.method), r.method_reason.c_str(), r.step,
              r.substeps, r.iterations, r.double_simulations, r.jet_simulations, r.jacobian_cost_ratio, r.jet_width,
              r.jacobian_passes, r.bytes_per_sample, samples, r.wall_seconds, o.result.success ? 1 : 0,
              o.result.initial_cost, o.result.cost);
  std::fflush(stdout);
}

void BM_ActuatorFit(benchmark::State& state) {
  using S = ActuatorSystem;
  const EffectSet effects{Effect::transport_delay,  Effect::valve_overlap,    Effect::pressure_losses,
                          Effect::internal_leakage, Effect::coulomb_friction, Effect::viscous_friction};
  hydroid::testing::SyntheticSpec spec;
  spec.label = "actuator_10s_2kHz";
  spec.time = hydroid::testing::uniform_time(10.0, 2000.0);
  spec.inputs["u"] =
      hydroid::testing::multisine(spec.time, {0.9, 1.7, 4.3, 9.1, 17.0, 33.0, 61.0, 97.0, 151.0}, 0.03, 3);
  spec.outputs = {"y", "pA", "pB", "x", "F"};
  spec.noise = {{"y", 5e-6}, {"pA", 2e4}, {"pB", 2e4}, {"x", 2e-3}, {"F", 100.0}};
  spec.offsets = {{"pA", 5e4}};
  spec.tolerance = 1e-8;
  hs::SystemFitSetup s;
  s.options.system = "actuator";
  s.options.effects = effects;
  s.options.offsets = {"pA"};
  s.options.method = static_cast<hs::Method>(state.range(0));
  for (auto [name, factor] : std::vector<std::pair<const char*, double>>{{"valve.natural_frequency", 1.5},
                                                                         {"valve.damping_ratio", 0.6},
                                                                         {"valve.delay", 2.0},
                                                                         {"valve.flow_coefficient", 0.7},
                                                                         {"cylinder.bulk_modulus", 0.6},
                                                                         {"cylinder.leakage_coefficient", 2.0},
                                                                         {"friction.coulomb_force", 0.5},
                                                                         {"friction.viscous_coefficient", 2.0},
                                                                         {"table.mass_share", 0.7}})
    add_free<S>(s, name, factor);
  s.signals = {hydroid::system_fit::signal_spec("y", 5e-6), hydroid::system_fit::signal_spec("pA", 2e4), hydroid::system_fit::signal_spec("pB", 2e4), hydroid::system_fit::signal_spec("x", 2e-3), hydroid::system_fit::signal_spec("F", 100.0)};
  s.estimation = {hydroid::testing::make_synthetic(S(effects), defaults<S>(), spec)};
  s.solver.max_iterations = 50;
  hs::SystemFitOutcome o;
  for (auto _ : state) o = hs::find_system_fit(S::declaration().name)->fit(s);
  report(state, o, spec.time.size());
}

void BM_BoomFit(benchmark::State& state) {
  using S = BoomSystem;
  const EffectSet effects{Effect::transport_delay, Effect::coulomb_friction, Effect::viscous_friction};
  hydroid::testing::SyntheticSpec spec;
  spec.label = "boom_20s_1kHz";
  spec.time = hydroid::testing::uniform_time(20.0, 1000.0);
  spec.inputs["u"] = hydroid::testing::multisine(spec.time, {0.2, 0.4, 1.1, 2.3, 4.1, 7.3}, 0.07, 7);
  std::vector<double> pS(spec.time.size());
  for (std::size_t k = 0; k < pS.size(); ++k) pS[k] = 20e6 * (1.0 - 0.03 * std::sin(2.0 * M_PI * 1.3 * spec.time[k]));
  spec.inputs["pS"] = pS;
  spec.inputs["pT"] = {0.0};
  spec.outputs = {"theta", "pA", "pB"};
  spec.noise = {{"theta", 1e-4}, {"pA", 5e4}, {"pB", 5e4}, {"pS", 5e4}};
  spec.tolerance = 1e-8;
  hs::SystemFitSetup s;
  s.options.system = "boom";
  s.options.effects = effects;
  s.options.constant_inputs = {{"pT", 0.0}};
  s.options.method = static_cast<hs::Method>(state.range(0));
  for (auto [name, factor] : std::vector<std::pair<const char*, double>>{{"valve.natural_frequency", 1.5},
                                                                         {"valve.delay", 0.6},
                                                                         {"valve.nominal_flow_PA", 0.7},
                                                                         {"valve.nominal_flow_PB", 1.4},
                                                                         {"cylinder.bulk_modulus", 0.6},
                                                                         {"friction.coulomb_force", 0.5},
                                                                         {"friction.viscous_coefficient", 2.0},
                                                                         {"arm.arm_mass", 0.8}})
    add_free<S>(s, name, factor);
  s.signals = {hydroid::system_fit::signal_spec("theta", 1e-4), hydroid::system_fit::signal_spec("pA", 5e4), hydroid::system_fit::signal_spec("pB", 5e4)};
  s.estimation = {hydroid::testing::make_synthetic(S(effects, "open_loop"), defaults<S>(), spec)};
  s.solver.max_iterations = 50;
  hs::SystemFitOutcome o;
  for (auto _ : state) o = hs::find_system_fit(S::declaration().name)->fit(s);
  report(state, o, spec.time.size());
}

}  // namespace

// Argument: 0 = automatic method, 1 = single shooting, 2 = multiple shooting (hs::Method order).
BENCHMARK(BM_ActuatorFit)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_BoomFit)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1);

BENCHMARK_MAIN();
