// Whole-system fits of pressures read through first-order anti-alias filters (the signals'
// "anti_alias_cutoff", models/sensor/anti_alias_filter.h). Data: the toy cylinder (toy_cylinder.h,
// Rosenbrock reference integrator) sampled at 20 kHz without noise; its pressures through a 250 Hz
// first-order filter integrated at 20 kHz with the output's two-sample mean held over each step
// (another discretisation than the fit's first-order hold at the record rate; O(h^2)); every 10th
// sample kept (2 kHz) and seeded noise added. Declared, the fit recovers the parameters as the
// unfiltered toy fits do (within 4 sigma + 0.5 %, toy_fit_test.cc) at residual variance < 1.2;
// undeclared, the filter's 0.64 ms lag (1.3 samples) passes for compliance.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "ident/system_fit/system_fitter.h"
#include "tests/system_fit/toy_cylinder.h"
#include "tests/testing/fit_data.h"

namespace hydroid::system_fit {
namespace {

using testing::ToyCylinder;

constexpr double kCutoff = 250.0;  // [Hz]
const EffectSet& kEffects = testing::kToyEffects;
using testing::toy_truth;

/// The recording: 20 kHz reference, pressures filtered, 2 kHz kept, noise 20 um / 0.5 bar.
Experiment filtered_experiment(const std::string& label, double duration, const std::vector<double>& frequencies,
                               double amplitude, unsigned seed) {
  testing::SyntheticSpec spec;
  spec.label = label;
  spec.time = testing::uniform_time(duration, 20000.0);
  spec.inputs["u"] = testing::multisine(spec.time, frequencies, amplitude, seed);
  spec.inputs["pS"] = {10e6};
  spec.outputs = {"y", "pA", "pB"};
  spec.seed = seed;
  const Experiment fine = testing::make_synthetic(ToyCylinder(kEffects), toy_truth(), spec);

  const double tau = 1.0 / (2.0 * M_PI * kCutoff);
  Experiment e = fine;
  e.time.clear();
  for (std::size_t k = 0; k < fine.time.size(); k += 10) e.time.push_back(fine.time[k]);
  std::mt19937 rng(seed + 100);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (std::size_t s = 0; s < fine.signals.size(); ++s) {
    const Signal& in = fine.signals[s];
    std::vector<double> values = in.values;
    if (in.name == "pA" || in.name == "pB") {
      double z = values.front();
      for (std::size_t k = 1; k < values.size(); ++k) {
        const double a = std::exp(-(fine.time[k] - fine.time[k - 1]) / tau);
        z = a * z + (1.0 - a) * 0.5 * (in.values[k - 1] + in.values[k]);
        values[k] = z;
      }
    }
    Signal& out = e.signals[s];
    out.values.clear();
    const double sigma = in.name == "y" ? 2e-5 : (in.name == "u" ? 0.0 : 5e4);
    for (std::size_t k = 0; k < values.size(); k += 10) out.values.push_back(values[k] + sigma * normal(rng));
  }
  return e;
}

SystemFitSetup setup(bool declared) {
  SystemFitSetup s;
  s.options.system = "toy_cylinder";
  s.options.effects = kEffects;
  s.options.method = Method::kSingleShooting;
  s.options.constant_inputs = {{"pS", 10e6}};
  const std::vector<double> t = toy_truth();
  for (const auto& [name, factor] : {std::pair{"valve.flow_coefficient", 0.7}, std::pair{"oil.bulk_modulus", 0.7},
                                     std::pair{"load.mass", 1.4}, std::pair{"cylinder.leakage_coefficient", 0.5}}) {
    fit::ParameterSpec p;
    p.name = name;
    p.free = true;
    p.start = t[ToyCylinder::declaration().parameter_index(name)] * factor;
    if (std::string(name) == "load.mass") {
      p.lower = 25.0;
      p.upper = 200.0;
    }
    s.parameters.push_back(p);
  }
  s.signals = {signal_spec("y", 2e-5), signal_spec("pA", 5e4), signal_spec("pB", 5e4)};
  if (declared)
    for (auto& sig : s.signals)
      if (sig.name != "y") sig.anti_alias_cutoff = kCutoff;
  s.estimation = {filtered_experiment("estimation", 1.0, {0.7, 2.3, 5.1, 11.0, 23.0, 41.0, 67.0, 89.0}, 0.04, 11)};
  s.validation = {filtered_experiment("validation", 0.6, {1.1, 3.7, 7.9, 17.0, 31.0, 53.0, 79.0}, 0.045, 23)};
  s.solver.max_iterations = 60;
  return s;
}

bool ensure_registered() {
  static const bool registered = testing::register_toy_cylinder_fit();
  return registered;
}

TEST(SensorFilterFit, DeclaredFilterRecoversTheParametersAtTheNoiseFloor) {
  ASSERT_TRUE(ensure_registered());
  const SystemFitOutcome o = run_system_fit(setup(true));
  std::cout << format_system_fit_summary(o);
  ASSERT_TRUE(o.result.success) << o.result.message;
  const std::vector<double> t = toy_truth();
  std::size_t a = 0;
  for (std::size_t i = 0; i < o.job.parameters.size(); ++i) {
    if (!o.job.parameters[i].free) continue;
    ASSERT_TRUE(o.result.standard_error[a].has_value());
    EXPECT_LT(std::abs(o.result.estimate[i] - t[i]), 4.0 * *o.result.standard_error[a] + 5e-3 * std::abs(t[i]))
        << o.job.parameters[i].info.name << ": " << o.result.estimate[i] << " truth " << t[i];
    ++a;
  }
  EXPECT_LT(o.result.residual_variance, 1.2);
  for (const auto& q : o.result.validation_quality)
    EXPECT_LT(q.rmse, 1.1 * (q.signal == "y" ? 2e-5 : 5e4)) << q.signal;
}

TEST(SensorFilterFit, UndeclaredFilterBiasesTheBulkModulus) {
  // The lag reads as compliance: ignored, the fitted bulk modulus comes out far below the truth
  // (more than 5 standard errors; it was -11 %, 14 sigma), and the residual variance rises by more
  // than 3 of its scatter sqrt(2 / (m - n)) over the declared fit's.
  ASSERT_TRUE(ensure_registered());
  const SystemFitOutcome declared = run_system_fit(setup(true));
  const SystemFitOutcome ignored = run_system_fit(setup(false));
  std::cout << format_system_fit_summary(ignored);
  ASSERT_TRUE(declared.result.success && ignored.result.success);
  const std::size_t i = ToyCylinder::declaration().parameter_index("oil.bulk_modulus");
  const double truth_b = toy_truth()[i];
  const double sigma_b = *ignored.result.standard_error[1];  // free order: Kv, B, m, Cl
  std::cout << "bulk modulus: truth " << truth_b << ", declared " << declared.result.estimate[i] << ", ignored "
            << ignored.result.estimate[i] << " +- " << sigma_b << "; residual variance " << declared.result.residual_variance
            << " -> " << ignored.result.residual_variance << "\n";
  EXPECT_LT(ignored.result.estimate[i], truth_b - 5.0 * sigma_b);
  const double m = 3.0 * 2001.0;  // residuals: 3 signals x 2001 samples
  EXPECT_GT(ignored.result.residual_variance - declared.result.residual_variance, 3.0 * std::sqrt(2.0 / m));
}

}  // namespace
}  // namespace hydroid::system_fit
