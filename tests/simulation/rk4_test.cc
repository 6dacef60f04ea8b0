// Fixed-step RK4 over the system concept: declarations, input interpolation, accuracy against the
// analytic mass-spring-damper, convergence order, divergence guard, Jet derivatives through the
// whole simulation (parameters and a transport delay) against finite differences.

#include "models/system/rk4.h"

#include <ceres/jet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/simulation/toy_systems.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;
using testing::Oscillator;

std::vector<double> uniform_times(double t_end, double dt) {
  std::vector<double> t;
  const int n = static_cast<int>(std::lround(t_end / dt));
  for (int k = 0; k <= n; ++k) t.push_back(k * dt);
  return t;
}

InputTable force_table(const std::vector<double>& time, std::vector<double> force) {
  InputTable table{{"F"}, time, {std::move(force)}};
  EXPECT_EQ(table.Finalize(), "");
  return table;
}

std::vector<double> default_params() {
  std::vector<double> p;
  for (const auto& info : Oscillator::declaration().parameters) p.push_back(info.default_value);
  return p;
}

// Free damped oscillation from x0 at rest: x(t) = e^{-zeta w t}(x0 cos(wd t) + zeta w x0 / wd sin(wd t)).
double free_response(double t, double x0, const std::vector<double>& p) {
  const double w = std::sqrt(p[Oscillator::kStiffness] / p[Oscillator::kMass]);
  const double zeta = p[Oscillator::kDamping] / (2.0 * std::sqrt(p[Oscillator::kStiffness] * p[Oscillator::kMass]));
  const double wd = w * std::sqrt(1.0 - zeta * zeta);
  return std::exp(-zeta * w * t) * (x0 * std::cos(wd * t) + zeta * w * x0 / wd * std::sin(wd * t));
}

TEST(SystemDeclaration, ToysAreConsistentAndLookupsNameTheKnownNames) {
  const SystemDeclaration& d = Oscillator::declaration();
  EXPECT_EQ(d.Validate(), "");
  EXPECT_EQ(testing::OilColumn::declaration().Validate(), "");
  EXPECT_EQ(d.parameter_index("load.damping"), 2u);
  EXPECT_EQ(d.output_index("a"), 2u);
  try {
    d.parameter_index("load.massx");
    FAIL() << "expected std::out_of_range";
  } catch (const std::out_of_range& e) {
    EXPECT_THAT(e.what(), HasSubstr("no parameter 'load.massx'"));
    EXPECT_THAT(e.what(), HasSubstr("load.mass, load.stiffness, load.damping, input.delay"));
  }
  EXPECT_THROW(d.state_index("pA"), std::out_of_range);
  EXPECT_EQ(d.mode("").name, "default");
  EXPECT_THAT(d.mode("").inputs, ::testing::ElementsAre("F"));
  EXPECT_THROW(d.mode("closed_loop"), std::out_of_range);
}

TEST(SystemDeclaration, ValidateFindsInconsistencies) {
  SystemDeclaration d = Oscillator::declaration();
  d.effects.push_back({Effect::coulomb_friction, {"friction.coulomb"}, ""});
  EXPECT_THAT(d.Validate(), HasSubstr("effect coulomb_friction names undeclared parameter friction.coulomb"));
  d = Oscillator::declaration();
  d.states[1].name = "y";
  EXPECT_THAT(d.Validate(), HasSubstr("duplicate state y"));
}

TEST(EffectSet, NamesRoundTripAndUnsupportedEffectsAreListed) {
  for (std::size_t i = 0; i < kEffectCount; ++i) {
    const Effect e = static_cast<Effect>(i);
    ASSERT_TRUE(effect_from_name(effect_name(e)).has_value());
    EXPECT_EQ(*effect_from_name(effect_name(e)), e);
  }
  EXPECT_FALSE(effect_from_name("coulomb").has_value());
  EXPECT_EQ(std::string(effect_name(Effect::supply_pressure_drop)), "supply_pressure_drop");
  const EffectSet on{Effect::transport_delay, Effect::coulomb_friction};
  EXPECT_THAT(on.names(), ::testing::ElementsAre("transport_delay", "coulomb_friction"));
  EXPECT_EQ(EffectSet{Effect::transport_delay}.unsupported_by(Oscillator::declaration()), "");
  EXPECT_THAT(on.unsupported_by(Oscillator::declaration()),
              HasSubstr("does not support effect(s) coulomb_friction; supported effects: transport_delay"));
}

TEST(InputSource, InterpolatesLinearlyHoldsOutsideAndDifferentiatesInTime) {
  InputTable table{{"u", "pS"}, {0.0, 0.1, 0.2, 0.3}, {{0.0, 1.0, 3.0, 2.0}, {2e7}}};
  ASSERT_EQ(table.Finalize(), "");
  EXPECT_TRUE(table.uniform());
  const InputSource<double> in(table);
  EXPECT_DOUBLE_EQ(in(0, 0.05), 0.5);
  EXPECT_DOUBLE_EQ(in(0, 0.1), 1.0);
  EXPECT_DOUBLE_EQ(in(0, 0.25), 2.5);
  EXPECT_DOUBLE_EQ(in(0, -1.0), 0.0);
  EXPECT_DOUBLE_EQ(in(0, 9.0), 2.0);
  EXPECT_DOUBLE_EQ(in(1, 0.17), 2e7);

  using Jet = ceres::Jet<double, 1>;
  const InputSource<Jet> jet_in(table);
  const Jet delay(0.02, 0);  // u(t - D) at t = 0.17: inside the segment [0.1, 0.2], slope 20
  const Jet u = jet_in(0, Jet(0.17) - delay);
  EXPECT_NEAR(u.a, 1.0 + 20.0 * 0.05, 1e-12);
  EXPECT_NEAR(u.v[0], -20.0, 1e-12);

  InputTable bad{{"u"}, {0.0, 0.1, 0.1}, {{0.0, 1.0, 2.0}}};
  EXPECT_THAT(bad.Finalize(), HasSubstr("not strictly increasing at sample 3 (from 1)"));
  InputTable short_column{{"u"}, {0.0, 0.1, 0.2}, {{0.0, 1.0}}};
  EXPECT_THAT(short_column.Finalize(), HasSubstr("column 'u' has 2 values for 3 time samples"));

  InputTable nonuniform{{"u"}, {0.0, 0.1, 0.3, 0.35}, {{0.0, 1.0, 3.0, 2.0}}};
  ASSERT_EQ(nonuniform.Finalize(), "");
  EXPECT_FALSE(nonuniform.uniform());
  EXPECT_DOUBLE_EQ(InputSource<double>(nonuniform)(0, 0.2), 2.0);
  EXPECT_DOUBLE_EQ(InputSource<double>(nonuniform)(0, 0.325), 2.5);
}

TEST(Rk4, FreeOscillationMatchesAnalyticSolutionWithFourthOrderConvergence) {
  // w = sqrt(1e4 / 10) = 31.6 rad/s, zeta = 0.079; 1 s = 5 periods. RK4's global error is about
  // t w (w h)^4 / 120 relative: 2.6e-7 at h = 1 ms, so 1e-6 x0 holds with margin; halving h must
  // cut the error by 2^4 = 16 (asserted > 12 to allow for the rounding floor).
  const std::vector<double> p = default_params();
  const std::vector<double> time = uniform_times(1.0, 1e-3);
  const InputTable table = force_table(time, std::vector<double>(time.size(), 0.0));
  const Oscillator sys(EffectSet{});
  const double x0[2] = {0.01, 0.0};

  auto max_error = [&](double max_step) {
    Trajectory<double> out;
    Rk4Options options;
    options.max_step = max_step;
    const SimulationStatus status = simulate_rk4(sys, p.data(), InputSource<double>(table), time, options, &out, x0);
    EXPECT_TRUE(status.ok) << status.message;
    EXPECT_EQ(out.samples(), time.size());
    EXPECT_EQ(status.steps, static_cast<std::size_t>(std::lround(1.0 / std::min(1e-3, max_step > 0 ? max_step : 1e-3))));
    double error = 0.0;
    for (std::size_t k = 0; k < out.samples(); ++k) {
      error = std::max(error, std::abs(out.output(k, 0) - free_response(time[k], x0[0], p)));
    }
    return error;
  };
  const double e1 = max_error(0.0);
  const double e2 = max_error(0.5e-3);
  EXPECT_LT(e1, 1e-6 * x0[0]);
  EXPECT_GT(e1 / e2, 12.0);
  EXPECT_LT(e1 / e2, 20.0);
}

TEST(Rk4, SubstepCountRoundsToDivisors) {
  EXPECT_EQ(rk4_substeps(1e-3, 0.0), 1);
  EXPECT_EQ(rk4_substeps(1e-3, 2.5e-4), 4);
  EXPECT_EQ(rk4_substeps(1e-3, 3e-4), 4);
  EXPECT_EQ(rk4_substeps(1e-3, 5e-3), 1);
}

TEST(Rk4, InitialStateIsStaticEquilibriumSoAConstantForceDoesNotMove) {
  const std::vector<double> p = default_params();
  const std::vector<double> time = uniform_times(0.2, 1e-3);
  const InputTable table = force_table(time, std::vector<double>(time.size(), 100.0));
  Trajectory<double> out;
  const SimulationStatus status =
      simulate_rk4(Oscillator(EffectSet{}), p.data(), InputSource<double>(table), time, {}, &out);
  ASSERT_TRUE(status.ok) << status.message;
  for (std::size_t k = 0; k < out.samples(); ++k) {
    EXPECT_NEAR(out.output(k, 0), 100.0 / 1e4, 1e-15);
    EXPECT_NEAR(out.output(k, 2), 0.0, 1e-12);
  }
}

TEST(Rk4, DivergenceGuardReportsTimeAndStateInsteadOfNaN) {
  // Negative damping c = -2000 N s/m: growth rate -c / 2m = 100 1/s, so x passes 1e6 x its scale
  // (1e-2 m) after ln(1e6 * 1e-2 / 1e-2) / 100 = 0.14 s.
  std::vector<double> p = default_params();
  p[Oscillator::kDamping] = -2000.0;
  const std::vector<double> time = uniform_times(5.0, 1e-3);
  const InputTable table = force_table(time, std::vector<double>(time.size(), 0.0));
  const double x0[2] = {0.01, 0.0};
  Trajectory<double> out;
  const SimulationStatus status =
      simulate_rk4(Oscillator(EffectSet{}), p.data(), InputSource<double>(table), time, {}, &out, x0);
  ASSERT_FALSE(status.ok);
  EXPECT_THAT(status.message, HasSubstr("diverged"));
  EXPECT_TRUE(status.state == "y" || status.state == "v") << status.state;
  EXPECT_GT(status.time, 0.05);
  EXPECT_LT(status.time, 0.3);
  EXPECT_LT(out.samples(), time.size());
  for (double y : out.outputs) EXPECT_TRUE(std::isfinite(y));

  // A step far outside RK4's stability region (|lambda| h = 31.6 x 0.1 = 3.2 > 2.83) is caught too.
  const std::vector<double> coarse = uniform_times(20.0, 0.1);
  const InputTable coarse_table = force_table(coarse, std::vector<double>(coarse.size(), 0.0));
  const SimulationStatus unstable = simulate_rk4(Oscillator(EffectSet{}), default_params().data(),
                                                 InputSource<double>(coarse_table), coarse, {}, &out, x0);
  EXPECT_FALSE(unstable.ok);
}

// Whole-simulation derivative: x(t_k) with Jet parameters against central finite differences of
// the double simulation. Relative FD step 1e-5 (central difference error ~ h^2 f''' ~ 1e-10
// relative, rounding ~ 1e-16 / 1e-5 = 1e-11), so 1e-6 relative to the largest |dx/dp * scale|.
TEST(Rk4, JetDerivativesThroughTheSimulationMatchFiniteDifferences) {
  using Jet = ceres::Jet<double, 4>;
  std::vector<double> p = default_params();
  p[Oscillator::kDelay] = 2.3e-3;  // t - D never on a sample (kink of the linear input)
  const std::vector<double> time = uniform_times(0.3, 1e-3);
  std::vector<double> force;
  for (double t : time) force.push_back(100.0 * std::sin(2.0 * M_PI * 7.0 * t) + 30.0 * std::sin(2.0 * M_PI * 23.0 * t));
  const InputTable table = force_table(time, force);
  const Oscillator sys(EffectSet{Effect::transport_delay});
  Rk4Options options;
  options.max_step = 0.5e-3;

  std::vector<Jet> pj(4);
  for (int i = 0; i < 4; ++i) pj[i] = Jet(p[i], i);
  Trajectory<Jet> jet_out;
  ASSERT_TRUE(simulate_rk4(sys, pj.data(), InputSource<Jet>(table), time, options, &jet_out).ok);

  auto simulate = [&](const std::vector<double>& q) {
    Trajectory<double> out;
    EXPECT_TRUE(simulate_rk4(sys, q.data(), InputSource<double>(table), time, options, &out).ok);
    return out;
  };
  const Trajectory<double> nominal = simulate(p);
  for (std::size_t k = 0; k < nominal.samples(); ++k) {
    ASSERT_NEAR(jet_out.output(k, 0).a, nominal.output(k, 0), 1e-15);
  }
  const double scale[4] = {10.0, 1e4, 50.0, 1e-3};
  for (int i = 0; i < 4; ++i) {
    const double h = 1e-5 * scale[i];
    std::vector<double> plus = p, minus = p;
    plus[i] += h;
    minus[i] -= h;
    const Trajectory<double> up = simulate(plus), down = simulate(minus);
    double reference = 0.0;
    for (std::size_t k = 0; k < nominal.samples(); ++k)
      reference = std::max(reference, std::abs(jet_out.output(k, 0).v[i] * scale[i]));
    ASSERT_GT(reference, 0.0) << "parameter " << i << " has no effect";
    for (std::size_t k = 0; k < nominal.samples(); k += 10) {
      const double fd = (up.output(k, 0) - down.output(k, 0)) / (2.0 * h);
      EXPECT_NEAR(jet_out.output(k, 0).v[i] * scale[i], fd * scale[i], 1e-6 * reference)
          << "d x(t = " << time[k] << ") / d " << Oscillator::declaration().parameters[i].name;
    }
  }
}

}  // namespace
}  // namespace hydroid
