// Whole-system fits of the toolkit's real systems, `actuator` (paper) and `boom` (report): data from
// the Rosenbrock reference integrator with sensor noise (and a constant offset on one pressure
// sensor, fitted), 8-9 parameters from starts off by factors up to 2, validation on a separate
// experiment with a different excitation. Short records keep each test to seconds.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <stdexcept>

#include "ident/system_fit/system_fit.h"
#include "models/systems/actuator.h"
#include "models/systems/boom.h"
#include "tests/testing/fit_data.h"

namespace hydroid::system_fit {
namespace {

template <typename S>
std::vector<double> defaults() {
  std::vector<double> p;
  for (const auto& row : S::declaration().parameters) p.push_back(row.default_value);
  return p;
}

template <typename S>
fit::ParameterSpec free_at(const std::string& name, double factor) {
  fit::ParameterSpec p;
  p.name = name;
  p.free = true;
  p.start = S::declaration().parameters[S::declaration().parameter_index(name)].default_value * factor;
  return p;
}

/// The system's registered fit (ident/systems/NAME.cc), as `hydroid fit` and diagnosis run it;
/// calling fit_system<S> here would compile its eight Jet widths once more in this test.
template <typename S>
SystemFitOutcome registered_fit(const SystemFitSetup& setup) {
  const SystemFitEntry* entry = find_system_fit(S::declaration().name);
  if (entry == nullptr) throw std::logic_error("no registered fit for " + S::declaration().name);
  return entry->fit(setup);
}

/// |estimate - truth| < 4 sigma + 1 % |truth| (4 sigma: noise; 1 %: fixed-step RK4 against the
/// Rosenbrock reference and the noisy measured inputs, both deterministic biases).
void expect_recovered(const SystemFitOutcome& o, const std::vector<double>& truth, double relative = 1e-2) {
  std::size_t a = 0;
  for (std::size_t i = 0; i < o.job.parameters.size(); ++i) {
    if (!o.job.parameters[i].free) continue;
    const double t = truth[i];
    ASSERT_TRUE(o.result.standard_error[a].has_value()) << o.job.parameters[i].info.name;
    const double sigma = *o.result.standard_error[a];
    EXPECT_LT(std::abs(o.result.estimate[i] - t), 4.0 * sigma + relative * std::abs(t))
        << o.job.parameters[i].info.name << ": estimate " << o.result.estimate[i] << " truth " << t << " sigma " << sigma;
    ++a;
  }
}

// --- actuator (open loop, u given; regulated supply pressure constant) ------------------------------

const EffectSet kActuatorEffects{Effect::transport_delay,  Effect::valve_overlap,    Effect::pressure_losses,
                                 Effect::internal_leakage, Effect::coulomb_friction, Effect::viscous_friction};

Experiment actuator_experiment(const std::string& label, double duration, const std::vector<double>& f, double amplitude,
                               unsigned seed) {
  testing::SyntheticSpec spec;
  spec.label = label;
  spec.time = testing::uniform_time(duration, 2000.0);
  spec.inputs["u"] = testing::multisine(spec.time, f, amplitude, seed);
  spec.outputs = {"y", "pA", "pB", "x", "F"};
  // LVDT 5 um, pressure transducers 0.2 bar, spool 0.2 %, load cell 100 N; pA offset +0.5 bar.
  spec.noise = {{"y", 5e-6}, {"pA", 2e4}, {"pB", 2e4}, {"x", 2e-3}, {"F", 100.0}};
  spec.offsets = {{"pA", 5e4}};
  spec.seed = seed;
  spec.tolerance = 1e-8;
  return testing::make_synthetic(ActuatorSystem(kActuatorEffects), defaults<ActuatorSystem>(), spec);
}

TEST(ActuatorSystemFit, NineParametersAndAnOffsetFromStartsOffByTwo) {
  using S = ActuatorSystem;
  SystemFitSetup s;
  s.options.system = "actuator";
  s.options.effects = kActuatorEffects;
  s.options.offsets = {"pA"};
  s.options.method = Method::kSingleShooting;
  s.parameters = {free_at<S>("valve.natural_frequency", 1.5), free_at<S>("valve.damping_ratio", 0.6),
                  free_at<S>("valve.delay", 2.0),             free_at<S>("valve.flow_coefficient", 0.7),
                  free_at<S>("cylinder.bulk_modulus", 0.6),   free_at<S>("cylinder.leakage_coefficient", 2.0),
                  free_at<S>("friction.coulomb_force", 0.5),  free_at<S>("friction.viscous_coefficient", 2.0),
                  free_at<S>("table.mass_share", 0.7)};
  // Bounds where the declared domain would put the RK4 step rule at absurd corners (a 5 kHz
  // valve, a 1e6 N s/m damper on a 1 kg mass): +-factor 3 around the nominal values.
  for (auto& p : s.parameters) {
    const double nominal = S::declaration().parameters[S::declaration().parameter_index(p.name)].default_value;
    p.lower = nominal / 3.0;
    p.upper = nominal * 3.0;
  }
  s.signals = {signal_spec("y", 5e-6), signal_spec("pA", 2e4), signal_spec("pB", 2e4), signal_spec("x", 2e-3), signal_spec("F", 100.0)};
  s.estimation = {actuator_experiment("actuator_estimation", 1.0, {1.7, 4.3, 9.1, 17.0, 33.0, 61.0, 97.0, 151.0}, 0.035, 3)};
  s.validation = {actuator_experiment("actuator_validation", 0.5, {2.3, 7.1, 23.0, 47.0, 83.0, 127.0}, 0.04, 5)};
  s.solver.max_iterations = 40;
  const SystemFitOutcome o = registered_fit<S>(s);
  std::cout << format_system_fit_summary(o);
  ASSERT_TRUE(o.result.success) << o.result.message;
  std::vector<double> truth = defaults<S>();
  truth.push_back(5e4);  // offset.pA
  expect_recovered(o, truth);
  EXPECT_EQ(o.report.jet_width, 12);  // 10 columns
  EXPECT_EQ(o.report.jacobian_passes, 1);
  // Validation floors: fit % > 95 for y, x and F; > 80 for the pressures (noise-limited), and
  // RMSE < 1.2 sigma everywhere.
  ASSERT_EQ(o.result.validation_quality.size(), 5u);
  for (const auto& q : o.result.validation_quality) {
    EXPECT_GT(q.fit_percent, q.signal == "pA" || q.signal == "pB" ? 80.0 : 95.0) << q.signal;
    for (const auto& sig : s.signals)
      if (sig.name == q.signal) {
        EXPECT_LT(q.rmse, 1.2 * sig.sigma) << q.signal;
      }
  }
}

// --- boom (open loop, measured supply pressure drives the simulation) -------------------------------

const EffectSet kBoomEffects{Effect::transport_delay, Effect::coulomb_friction, Effect::viscous_friction};

Experiment boom_experiment(const std::string& label, double duration, const std::vector<double>& f, double amplitude,
                           unsigned seed) {
  testing::SyntheticSpec spec;
  spec.label = label;
  spec.time = testing::uniform_time(duration, 1000.0);
  spec.inputs["u"] = testing::multisine(spec.time, f, amplitude, seed);
  std::vector<double> pS(spec.time.size());
  for (std::size_t k = 0; k < pS.size(); ++k) pS[k] = 20e6 * (1.0 - 0.03 * std::sin(2.0 * M_PI * 1.3 * spec.time[k]));
  spec.inputs["pS"] = pS;
  spec.inputs["pT"] = {0.0};
  spec.outputs = {"theta", "pA", "pB"};
  // Angle encoder 1e-4 rad, pressures 0.5 bar, supply transducer 0.5 bar.
  spec.noise = {{"theta", 1e-4}, {"pA", 5e4}, {"pB", 5e4}, {"pS", 5e4}};
  spec.seed = seed;
  spec.tolerance = 1e-8;
  return testing::make_synthetic(BoomSystem(kBoomEffects, "open_loop"), defaults<BoomSystem>(), spec);
}

TEST(BoomSystemFit, EightParametersOpenLoopWithMeasuredSupplyPressure) {
  using S = BoomSystem;
  SystemFitSetup s;
  s.options.system = "boom";
  s.options.effects = kBoomEffects;
  s.options.constant_inputs = {{"pT", 0.0}};
  s.options.method = Method::kSingleShooting;
  s.parameters = {free_at<S>("valve.natural_frequency", 1.5), free_at<S>("valve.delay", 0.6),
                  free_at<S>("valve.nominal_flow_PA", 0.7),   free_at<S>("valve.nominal_flow_PB", 1.4),
                  free_at<S>("cylinder.bulk_modulus", 0.6),   free_at<S>("friction.coulomb_force", 0.5),
                  free_at<S>("friction.viscous_coefficient", 2.0), free_at<S>("arm.arm_mass", 0.8)};
  for (auto& p : s.parameters) {
    const double nominal = S::declaration().parameters[S::declaration().parameter_index(p.name)].default_value;
    p.lower = nominal / 3.0;
    p.upper = nominal * 3.0;
  }
  s.signals = {signal_spec("theta", 1e-4), signal_spec("pA", 5e4), signal_spec("pB", 5e4)};
  s.estimation = {boom_experiment("boom_estimation", 3.0, {0.4, 1.1, 2.3, 4.1, 7.3}, 0.08, 7)};
  s.validation = {boom_experiment("boom_validation", 2.0, {0.6, 1.7, 3.1, 5.9}, 0.09, 9)};
  s.solver.max_iterations = 40;
  const SystemFitOutcome o = registered_fit<S>(s);
  std::cout << format_system_fit_summary(o);
  ASSERT_TRUE(o.result.success) << o.result.message;
  expect_recovered(o, defaults<S>());
  EXPECT_EQ(o.report.jet_width, 8);
  ASSERT_EQ(o.result.validation_quality.size(), 3u);
  for (const auto& q : o.result.validation_quality) {
    EXPECT_GT(q.fit_percent, q.signal == "theta" ? 95.0 : 80.0) << q.signal;
    for (const auto& sig : s.signals)
      if (sig.name == q.signal) {
        EXPECT_LT(q.rmse, 1.2 * sig.sigma) << q.signal;
      }
  }
}

}  // namespace
}  // namespace hydroid::system_fit
