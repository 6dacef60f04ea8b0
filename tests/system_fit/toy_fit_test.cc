// Whole-system fits on the toy valve-cylinder-mass system (toy_cylinder.h): data from the Rosenbrock
// reference integrator with sensor noise, sensor offsets and a noisy measured supply pressure;
// 7 physical parameters + 1 sensor offset fitted from starts off by factors up to 2; validation
// on a separate experiment with a different excitation.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "ident/system_fit/system_fitter.h"
#include "tests/system_fit/toy_cylinder.h"
#include "tests/testing/fit_data.h"

namespace hydroid::system_fit {
namespace {

using testing::ToyCylinder;
using ::testing::HasSubstr;

const EffectSet& kEffects = testing::kToyEffects;
using testing::toy_truth;

// Noise: 20 um on y, 0.5 bar on the pressures, 0.2 bar on the measured pS; offsets +0.3 bar on pA
// (fitted as offset.pA) and -0.05 bar on pB (not fitted: a bias of 1/10 sigma, absorbed in the
// tolerances below).
Experiment experiment(const std::string& label, double duration, const std::vector<double>& frequencies,
                      double amplitude, unsigned seed, bool closed_loop = false) {
  testing::SyntheticSpec spec;
  spec.label = label;
  spec.time = testing::uniform_time(duration, 2000.0);
  spec.inputs[closed_loop ? "theta_ref" : "u"] = testing::multisine(spec.time, frequencies, amplitude, seed);
  std::vector<double> pS(spec.time.size());
  for (std::size_t k = 0; k < pS.size(); ++k) pS[k] = 10e6 * (1.0 + 0.02 * std::sin(2.0 * M_PI * 3.0 * spec.time[k]));
  spec.inputs["pS"] = pS;
  spec.outputs = {"y", "pA", "pB"};
  spec.noise = {{"y", 2e-5}, {"pA", 5e4}, {"pB", 5e4}, {"pS", 2e4}};
  spec.offsets = {{"pA", 3e4}, {"pB", -5e3}};
  spec.seed = seed;
  return testing::make_synthetic(ToyCylinder(kEffects, closed_loop ? "closed_loop" : ""), toy_truth(), spec);
}

bool ensure_registered() {
  static const bool registered = testing::register_toy_cylinder_fit();
  return registered;
}

/// Truth of the extended parameter vector (declared parameters, then offset.pA).
std::vector<double> extended_truth() {
  std::vector<double> t = toy_truth();
  t.push_back(3e4);
  return t;
}

const std::vector<double> kEstimationFrequencies{0.7, 2.3, 5.1, 11.0, 23.0, 41.0, 67.0, 89.0};
const std::vector<double> kValidationFrequencies{1.1, 3.7, 7.9, 17.0, 31.0, 53.0, 79.0};

// The free parameters with starts off by up to a factor of 2 from the truth.
SystemFitSetup toy_setup(double duration) {
  SystemFitSetup s;
  s.options.system = "toy_cylinder";
  s.options.effects = kEffects;
  s.options.offsets = {"pA"};
  const std::vector<double> t = toy_truth();
  // Bounds narrower than the declared domains where the domain's corners would force tiny RK4
  // steps: the Coulomb regularisation acts as a damper Fc / (1 mm/s) at v = 0, a real pole at
  // -Fc / (1e-3 m) = -1.2e4 1/s at (Fc = 300 N, m = 25 kg), which sets the step (3 per sample).
  auto free = [&](const char* name, double factor, double lower = -1.0, double upper = -1.0) {
    const std::size_t i = ToyCylinder::declaration().parameter_index(name);
    fit::ParameterSpec p;
    p.name = name;
    p.free = true;
    p.start = t[i] * factor;
    if (lower >= 0.0) p.lower = lower;
    if (upper >= 0.0) p.upper = upper;
    s.parameters.push_back(p);
  };
  free("valve.time_constant", 2.0);
  free("valve.flow_coefficient", 0.5);
  free("oil.bulk_modulus", 0.6);
  free("load.mass", 1.8, 25.0, 200.0);
  free("friction.viscous_coefficient", 0.5, 0.0, 1e4);
  free("friction.coulomb_force", 2.0, 0.0, 300.0);
  free("cylinder.leakage_coefficient", 0.5);
  s.signals = {signal_spec("y", 2e-5), signal_spec("pA", 5e4), signal_spec("pB", 5e4)};
  s.estimation = {experiment("estimation", duration, kEstimationFrequencies, 0.04, 11)};
  s.validation = {experiment("validation", 1.0, kValidationFrequencies, 0.045, 23)};
  s.solver.max_iterations = 60;
  return s;
}

// |estimate - truth| < 4 sigma + 0.5 % |truth|: 4 sigma covers the noise (two-sided p < 1e-4 per
// parameter); the 0.5 % covers the deterministic bias of the fitting integrator (fixed-step RK4 at
// one step per 0.5 ms sample against the Rosenbrock reference) and of the unfitted pB offset, both
// measured below 0.2 % on these records.
// Validation on a separate experiment (other frequencies and amplitude). Sensor noise alone limits
// fit % to 100 (1 - sigma / std(y)): about 99 % for y but only about 61 % for the pressures (their
// swing is 2.5 sigma). Floors: fit % > 95 (y) and > 50 (pA, pB), and RMSE < 1.1 sigma for every
// signal (the model error adds less than 46 % of the noise).
void expect_validated(const SystemFitOutcome& o, double pressure_floor = 50.0) {
  ASSERT_EQ(o.result.validation_quality.size(), 3u);
  for (const auto& q : o.result.validation_quality) {
    EXPECT_GT(q.fit_percent, q.signal == "y" ? 95.0 : pressure_floor) << q.signal;
    EXPECT_LT(q.rmse, 1.1 * (q.signal == "y" ? 2e-5 : 5e4)) << q.signal;
  }
}

void expect_recovered(const SystemFitOutcome& o) {
  const std::vector<double> t = toy_truth();
  const auto& job = o.job;
  std::size_t a = 0;
  for (std::size_t i = 0; i < job.parameters.size(); ++i) {
    if (!job.parameters[i].free) continue;
    const double estimate = o.result.estimate[i];
    const double true_value = i < t.size() ? t[i] : 3e4;  // offset.pA
    ASSERT_TRUE(o.result.standard_error[a].has_value()) << job.parameters[i].info.name;
    const double sigma = *o.result.standard_error[a];
    EXPECT_LT(std::abs(estimate - true_value), 4.0 * sigma + 5e-3 * std::abs(true_value))
        << job.parameters[i].info.name << ": estimate " << estimate << " truth " << true_value << " sigma " << sigma;
    ++a;
  }
}

TEST(ToySystemFit, SingleShootingRecoversEightParametersAndValidates) {
  ASSERT_TRUE(ensure_registered());
  SystemFitSetup s = toy_setup(1.5);
  s.options.method = Method::kSingleShooting;
  const SystemFitOutcome o = run_system_fit(s);
  std::cout << format_system_fit_summary(o);
  ASSERT_TRUE(o.result.success) << o.result.message;
  expect_recovered(o);
  // cost(estimate) <= cost(truth), both through the fit engine's own problem (the FitModel adapter).
  EXPECT_LE(o.result.cost, fit::evaluate_cost(o.job, extended_truth()) * (1.0 + 1e-9));
  EXPECT_NEAR(fit::evaluate_cost(o.job, o.result.estimate), o.result.cost, 1e-9 * o.result.cost);
  EXPECT_LT(o.result.cost, 1e-2 * o.result.initial_cost);
  // One Jet simulation per Jacobian: width 8 = 7 parameters + 1 offset, one pass.
  EXPECT_EQ(o.report.jet_width, 8);
  EXPECT_EQ(o.report.jacobian_passes, 1);
  expect_validated(o);
  // Residual variance about 1: the sigmas match the noise, the model matches the data.
  EXPECT_LT(o.result.residual_variance, 1.2);
}

// The system as a fit-engine model: the engine's own run_fit (one parameter block with every
// table entry, SubsetManifold for the fixed ones, single-shooting blocks from the adapter) reaches
// the same estimate as the system-fit driver, within 1 % of a standard error.
TEST(ToySystemFit, FitEngineRunsTheSystemThroughTheModelAdapter) {
  ASSERT_TRUE(ensure_registered());
  SystemFitSetup s = toy_setup(0.75);
  s.options.method = Method::kSingleShooting;
  const SystemFitOutcome o = run_system_fit(s);
  ASSERT_TRUE(o.result.success) << o.result.message;
  fit::FitJob job = o.job;
  for (std::size_t i = 0; i < job.parameters.size(); ++i) job.parameters[i].value = o.result.start[i];
  const fit::FitResult engine = fit::run_fit(job);
  ASSERT_TRUE(engine.success) << engine.message;
  ASSERT_EQ(engine.free_count, o.result.free_count);
  std::size_t a = 0;
  for (std::size_t i = 0; i < job.parameters.size(); ++i) {
    if (!job.parameters[i].free) continue;
    EXPECT_NEAR(engine.estimate[i], o.result.estimate[i], 1e-2 * *o.result.standard_error[a]) << job.parameters[i].info.name;
    ASSERT_TRUE(engine.standard_error[a].has_value());
    EXPECT_NEAR(*engine.standard_error[a], *o.result.standard_error[a], 1e-2 * *o.result.standard_error[a]);
    ++a;
  }
  EXPECT_NEAR(engine.cost, o.result.cost, 1e-6 * o.result.cost);
}

TEST(ToySystemFit, MultipleShootingRecoversTheSameParameters) {
  ASSERT_TRUE(ensure_registered());
  SystemFitSetup s = toy_setup(1.5);
  s.options.method = Method::kMultipleShooting;
  s.options.segment_duration = 0.25;
  const SystemFitOutcome o = run_system_fit(s);
  std::cout << format_system_fit_summary(o);
  ASSERT_TRUE(o.result.success) << o.result.message;
  EXPECT_EQ(o.report.segments, 6);
  EXPECT_EQ(o.report.linear_solver, "SPARSE_NORMAL_CHOLESKY");
  // Segment width: 8 block columns + 5 start-state columns = 13 -> Jet<double, 16>, one pass.
  EXPECT_EQ(o.report.jet_width, 16);
  EXPECT_EQ(o.report.jacobian_passes, 1);
  // The segments join: defects below 10 continuity tolerances (1e-4 state scales each).
  EXPECT_LT(o.report.max_continuity_defect, 1e-3);
  expect_recovered(o);
  EXPECT_LE(fit::evaluate_cost(o.job, o.result.estimate), fit::evaluate_cost(o.job, extended_truth()) * 1.01);
  expect_validated(o);
}

// A refit that starts at the optimum (as a diagnosis polish does) with the step rule's corners in a
// box of +-50 % around that start: the bound corners (Coulomb force up to 300 N, mass down to 25 kg)
// set 3 RK4 steps per sample, the box fewer; both end at the same estimate within 0.1 standard
// errors (only the RK4 discretisation differs).
TEST(ToySystemFit, StepBoxAroundTheStartTakesFewerStepsToTheSameEstimate) {
  ASSERT_TRUE(ensure_registered());
  SystemFitSetup s = toy_setup(1.5);
  s.options.method = Method::kSingleShooting;
  const SystemFitOutcome first = run_system_fit(s);
  ASSERT_TRUE(first.result.success) << first.result.message;
  for (auto& p : s.parameters) p.start = first.result.estimate[static_cast<std::size_t>(first.job.index(p.name))];
  const SystemFitOutcome bounds = run_system_fit(s);
  s.options.step_box = 0.5;
  const SystemFitOutcome box = run_system_fit(s);
  ASSERT_TRUE(bounds.result.success && box.result.success);
  std::cout << "RK4 steps per sample: bound corners " << bounds.report.substeps << ", box " << box.report.substeps
            << " (" << box.report.step_reason << ")\n";
  EXPECT_LT(box.report.substeps, bounds.report.substeps);
  EXPECT_THAT(box.report.step_reason, HasSubstr("box +-0.5 around the start"));
  std::size_t a = 0;
  for (std::size_t i = 0; i < bounds.job.parameters.size(); ++i) {
    if (!bounds.job.parameters[i].free) continue;
    EXPECT_NEAR(box.result.estimate[i], bounds.result.estimate[i], 0.1 * *bounds.result.standard_error[a])
        << bounds.job.parameters[i].info.name;
    ++a;
  }
}

TEST(ToySystemFit, AutomaticMethodIsReportedAndFollowsTheRecordLength) {
  ASSERT_TRUE(ensure_registered());
  // Slowest lightly damped mode: the oil column, tau = 1/(zeta wn) ~ 0.05-0.1 s at the start.
  SystemFitSetup shorter = toy_setup(0.5);
  shorter.solver.max_iterations = 1;
  const SystemFitOutcome a = run_system_fit(shorter);
  EXPECT_EQ(a.report.method, Method::kSingleShooting) << a.report.method_reason;
  EXPECT_THAT(a.report.method_reason, HasSubstr("time constants of the slowest lightly-damped mode"));
  EXPECT_GT(a.report.slowest_time_constant, 0.0);
  shorter.options.auto_time_constants = 0.25 / a.report.slowest_time_constant;  // the record is now "long"
  const SystemFitOutcome b = run_system_fit(shorter);
  EXPECT_EQ(b.report.method, Method::kMultipleShooting) << b.report.method_reason;
  EXPECT_THAT(format_system_fit_summary(b), HasSubstr("multiple_shooting (automatic: the 0.5 s record spans"));
  const ParameterSet set = to_parameter_set(b);
  EXPECT_EQ(set.model, "toy_cylinder");
  EXPECT_EQ(set.fit_quality["system_fit"]["method"], "multiple_shooting");
}

TEST(ToySystemFit, ClosedLoopWithTheControllerInsideTheSystem) {
  ASSERT_TRUE(ensure_registered());
  SystemFitSetup s;
  s.options.system = "toy_cylinder";
  s.options.mode = "closed_loop";
  s.options.effects = kEffects;
  s.options.offsets = {"pA"};
  const std::vector<double> t = toy_truth();
  for (auto [name, factor] : std::vector<std::pair<const char*, double>>{
           {"valve.flow_coefficient", 0.6}, {"oil.bulk_modulus", 1.7}, {"load.mass", 0.6}, {"friction.viscous_coefficient", 1.9}}) {
    fit::ParameterSpec p;
    p.name = name;
    p.free = true;
    p.start = t[ToyCylinder::declaration().parameter_index(name)] * factor;
    if (std::string(name) == "load.mass") p.lower = 25.0;
    if (std::string(name) == "friction.viscous_coefficient") p.upper = 1e4;
    s.parameters.push_back(p);
  }
  // The leakage is held at its true value (the declared default is 1e-12, the truth 2e-12).
  fit::ParameterSpec leakage;
  leakage.name = "cylinder.leakage_coefficient";
  leakage.start = t[ToyCylinder::kLeakage];
  s.parameters.push_back(leakage);
  s.signals = {signal_spec("y", 2e-5), signal_spec("pA", 5e4), signal_spec("pB", 5e4)};
  // Reference: a multisine position demand of 1 mm per component; the command K_p e stays below
  // saturation (at 4 mm per component the 1e-3-wide clamp corners are crossed faster than one RK4
  // step and the fixed-step integration error biases the fit).
  s.estimation = {experiment("closed_estimation", 1.5, {0.9, 3.1, 8.0, 19.0, 37.0, 61.0, 83.0}, 1e-3, 31, true)};
  s.validation = {experiment("closed_validation", 1.0, {1.7, 5.3, 13.0, 29.0, 71.0}, 1.2e-3, 37, true)};
  const SystemFitOutcome o = run_system_fit(s);
  std::cout << format_system_fit_summary(o);
  ASSERT_TRUE(o.result.success) << o.result.message;
  expect_recovered(o);
  expect_validated(o, 0.0);
}

}  // namespace
}  // namespace hydroid::system_fit
