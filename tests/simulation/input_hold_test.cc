// Zero-order-held inputs (models/system/input_source.h, input_hold.h): reads at and between samples,
// inside an integrator step, delayed reads, and RK4 / Rosenbrock on a held force against the exact
// solution of a free mass (v = integral of F / m, which RK4 integrates exactly when the input is
// constant over each step).

#include <ceres/jet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ident/simulation/rosenbrock.h"
#include "models/system/input_hold.h"
#include "models/system/input_source.h"
#include "models/system/rk4.h"
#include "tests/simulation/toy_systems.h"

namespace hydroid {
namespace {

using testing::Oscillator;
using Jet = ceres::Jet<double, 1>;

InputTable held_force(const std::vector<double>& time, std::vector<double> force) {
  InputTable table{{"F"}, time, {std::move(force)}};
  table.holds = {InputHold::zero_order};
  EXPECT_EQ(table.Finalize(), "");
  return table;
}

// A free mass: no spring, no damper; the input is the force.
std::vector<double> free_mass(double mass) { return {mass, 0.0, 0.0, 0.0}; }

TEST(InputHold, DefaultsNamesAndTableShape) {
  EXPECT_EQ(standard_input_hold("u"), InputHold::zero_order);
  EXPECT_EQ(standard_input_hold("theta_ref"), InputHold::zero_order);
  EXPECT_EQ(standard_input_hold("u3"), InputHold::zero_order);
  EXPECT_EQ(standard_input_hold("pS"), InputHold::linear);
  EXPECT_EQ(standard_input_hold("F"), InputHold::linear);
  EXPECT_EQ(input_hold_from_name("zero_order"), InputHold::zero_order);
  EXPECT_EQ(input_hold_from_name("linear"), InputHold::linear);
  EXPECT_FALSE(input_hold_from_name("zoh").has_value());
  InputTable too_many{{"F"}, {0.0, 1.0}, {{0.0, 1.0}}};
  too_many.holds = {InputHold::linear, InputHold::zero_order};
  EXPECT_THAT(too_many.Finalize(), ::testing::HasSubstr("2 holds for 1 columns"));
}

TEST(InputHold, HeldReadsAreTheSampleValueUntilTheNextSample) {
  const InputTable table = held_force({0.0, 0.1, 0.2, 0.3}, {1.0, 4.0, -2.0, 5.0});
  const InputSource<double> in(table);
  EXPECT_EQ(in(0, -1.0), 1.0);
  EXPECT_EQ(in(0, 0.0), 1.0);
  EXPECT_EQ(in(0, 0.0999), 1.0);
  EXPECT_EQ(in(0, 0.1), 4.0);  // right-continuous at a sample
  EXPECT_EQ(in(0, 0.15), 4.0);
  EXPECT_EQ(in(0, 0.3), 5.0);
  EXPECT_EQ(in(0, 7.0), 5.0);
  // The same table read linearly interpolates.
  InputTable linear = table;
  linear.holds = {InputHold::linear};
  ASSERT_EQ(linear.Finalize(), "");
  EXPECT_DOUBLE_EQ(InputSource<double>(linear)(0, 0.15), 1.0);
}

TEST(InputHold, InsideAStepTheHeldValueCoversTheWholeStepIncludingItsEnd) {
  const InputTable table = held_force({0.0, 0.1, 0.2, 0.3}, {1.0, 4.0, -2.0, 5.0});
  const InputSource<double> in(table);
  // RK4's last stage of the step [0.1, 0.2] reads at 0.2: still the value held over the step.
  EXPECT_EQ(in.within_step(0.1, 0.2, 0.2)(0, 0.2), 4.0);
  EXPECT_EQ(in.within_step(0.1, 0.2, 0.1)(0, 0.1), 4.0);
  EXPECT_EQ(in.within_step(0.1, 0.15, 0.15)(0, 0.15), 4.0);  // a substep
  // A read delayed by a quarter step: the step [0.1, 0.2] seen as [0.075, 0.175] holds 1.0 for
  // 0.025 s and 4.0 for 0.075 s: average 3.25.
  EXPECT_NEAR(in.within_step(0.1, 0.2, 0.2)(0, 0.2 - 0.025), 3.25, 1e-12);
  // The same delayed read from any stage of that step gives the same average.
  EXPECT_NEAR(in.within_step(0.1, 0.2, 0.15)(0, 0.15 - 0.025), 3.25, 1e-12);
  // Across several samples (delay larger than a step): [0.05, 0.25] -> 1*0.05 + 4*0.1 - 2*0.05 over 0.2.
  EXPECT_NEAR(in.within_step(0.1, 0.3, 0.3)(0, 0.25), (0.05 + 0.4 - 0.1) / 0.2, 1e-12);
}

TEST(InputHold, DelayedReadIsContinuousInTheDelayWithTheAreaDerivative) {
  const InputTable table = held_force({0.0, 0.1, 0.2, 0.3}, {1.0, 4.0, -2.0, 5.0});
  const InputSource<Jet> in(table);
  const InputSource<Jet> step = in.within_step(0.1, 0.2, 0.2);
  for (double delay : {0.0, 1e-9, 0.03, 0.0999}) {
    const Jet d(delay, 0);
    const Jet value = step(0, Jet(0.2) - d);
    // The average over [a - D, b - D] = (1.0 D + 4.0 (0.1 - D)) / 0.1, so d/dD = -(4 - 1) / 0.1,
    // at D = 0 too (the derivative for D -> 0+).
    EXPECT_NEAR(value.a, 4.0 - 3.0 * delay / 0.1, 1e-9) << "D = " << delay;
    EXPECT_NEAR(value.v[0], -30.0, 1e-9) << "D = " << delay;
  }
}

TEST(InputHold, Rk4OnAHeldForceIsExactForAnySubstepCount) {
  // v(t_k) = sum_j F_j Ts / m: RK4 integrates a constant force exactly, and the held force is
  // constant over every step when the steps do not straddle a sample.
  const double ts = 1e-3;
  const double mass = 2.0;
  std::vector<double> time, force;
  for (int k = 0; k <= 200; ++k) {
    time.push_back(k * ts);
    force.push_back(std::sin(0.37 * k) + (k % 7 == 0 ? 3.0 : 0.0));
  }
  const InputTable table = held_force(time, force);
  const std::vector<double> p = free_mass(mass);
  const Oscillator system(EffectSet{});
  for (double max_step : {0.0, ts / 3.0, ts / 4.0}) {
    Rk4Options options;
    options.max_step = max_step;
    Trajectory<double> out;
    const double x0[2] = {0.0, 0.0};
    ASSERT_TRUE(simulate_rk4(system, p.data(), InputSource<double>(table), time, options, &out, x0).ok);
    double v = 0.0;
    double y = 0.0;
    for (std::size_t k = 0; k + 1 < time.size(); ++k) {
      y += v * ts + 0.5 * force[k] / mass * ts * ts;
      v += force[k] / mass * ts;
      EXPECT_NEAR(out.output(k + 1, 1), v, 1e-13) << "max_step " << max_step << " sample " << k + 1;
      EXPECT_NEAR(out.output(k + 1, 0), y, 1e-15) << "max_step " << max_step << " sample " << k + 1;
    }
  }
}

TEST(InputHold, DelayedHeldForceKeepsTheAreaAndItsDelayGradient) {
  // With F(t - D) held, the velocity at each sample is the area of the shifted staircase up to
  // there, for any D: the step average is exact in area. The Jet derivative dv/dD matches a central
  // finite difference.
  const double ts = 1e-3;
  const double mass = 2.0;
  std::vector<double> time, force;
  for (int k = 0; k <= 100; ++k) {
    time.push_back(k * ts);
    force.push_back(std::cos(0.21 * k) + 0.5 * (k % 5 == 0));
  }
  const InputTable table = held_force(time, force);
  EffectSet effects;
  effects.set(Effect::transport_delay);
  const Oscillator system(effects);
  auto area = [&](double t_end, double delay) {  // integral_0^t_end F_held(s - D) ds
    double sum = 0.0;
    for (std::size_t j = 0; j < time.size(); ++j) {
      const double from = std::max(j == 0 ? -1e9 : time[j] + delay, 0.0);
      const double to = std::min(j + 1 < time.size() ? time[j + 1] + delay : 1e9, t_end);
      if (to > from) sum += force[j] * (to - from);
    }
    return sum;
  };
  for (double delay : {0.0, 0.25 * ts, 0.5 * ts, 1.7 * ts}) {
    std::vector<double> p = free_mass(mass);
    p[Oscillator::kDelay] = delay;
    Trajectory<double> out;
    const double x0[2] = {0.0, 0.0};
    ASSERT_TRUE(simulate_rk4(system, p.data(), InputSource<double>(table), time, Rk4Options{}, &out, x0).ok);
    for (std::size_t k = 1; k < time.size(); ++k)
      EXPECT_NEAR(out.output(k, 1), area(time[k], delay) / mass, 1e-12) << "D " << delay << " sample " << k;

    std::vector<Jet> pj(p.begin(), p.end());
    pj[Oscillator::kDelay] = Jet(delay, 0);
    const Jet xj[2] = {Jet(0.0), Jet(0.0)};
    Trajectory<Jet> jet;
    ASSERT_TRUE(simulate_rk4(system, pj.data(), InputSource<Jet>(table), time, Rk4Options{}, &jet, xj).ok);
    const double h = 1e-7;
    std::vector<double> plus = p, minus = p;
    plus[Oscillator::kDelay] += h;
    minus[Oscillator::kDelay] = std::max(delay - h, 0.0);
    Trajectory<double> a, b;
    ASSERT_TRUE(simulate_rk4(system, plus.data(), InputSource<double>(table), time, Rk4Options{}, &a, x0).ok);
    ASSERT_TRUE(simulate_rk4(system, minus.data(), InputSource<double>(table), time, Rk4Options{}, &b, x0).ok);
    const std::size_t k = time.size() - 1;
    const double fd = (a.output(k, 1) - b.output(k, 1)) / (plus[Oscillator::kDelay] - minus[Oscillator::kDelay]);
    EXPECT_NEAR(jet.output(k, 1).v[0], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "D " << delay;
    // And it is the analytic one: -(F_held(t_end - D) - F_held(-D)) / m.
    const double analytic = -(InputSource<double>(table)(0, time[k] - delay - 1e-15) - force.front()) / mass;
    if (delay > 0.0) EXPECT_NEAR(jet.output(k, 1).v[0], analytic, 1e-9) << "D " << delay;
  }
}

TEST(InputHold, RosenbrockOnAHeldForceAgreesWithTheExactStaircase) {
  const double ts = 1e-2;
  const double mass = 2.0;
  std::vector<double> time, force;
  for (int k = 0; k <= 50; ++k) {
    time.push_back(k * ts);
    force.push_back(k % 10 < 5 ? 1.0 : -1.0);
  }
  const InputTable table = held_force(time, force);
  const Oscillator system(EffectSet{});
  const std::vector<double> p = free_mass(mass);
  RosenbrockOptions options;
  options.abs_tolerance = options.rel_tolerance = 1e-10;
  Trajectory<double> out;
  const double x0[2] = {0.0, 0.0};
  ASSERT_TRUE(simulate_rosenbrock(system, p.data(), table, time, options, &out, x0).ok);
  double v = 0.0;
  for (std::size_t k = 0; k + 1 < time.size(); ++k) {
    v += force[k] / mass * ts;
    EXPECT_NEAR(out.output(k + 1, 1), v, 1e-8) << "sample " << k + 1;
  }
}

}  // namespace
}  // namespace hydroid
