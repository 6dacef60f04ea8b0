// Tests of models/valve/valve_dynamics.h (paper eqs. (16)-(17), Fig. 7).
#include "models/valve/valve_dynamics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "tests/support/derivative_check.h"

namespace hydroid {
namespace {

struct Trace {
  std::vector<double> t, x, x_dot;
};

// Classical RK4 of the spool states with an input u(t) that is already delayed by the caller.
Trace simulate(const std::function<double(double)>& u_delayed, const ValveDynamicsParams<double>& p,
               const ValveDynamicsEffects& effects, double x0, double t_end, double h) {
  Trace trace;
  double x = x0, v = 0.0, t = 0.0;
  auto f = [&](double tt, double xx, double vv) { return valve_dynamics_derivative(u_delayed(tt), xx, vv, p, effects); };
  while (t <= t_end) {
    const auto k1 = f(t, x, v);
    trace.t.push_back(t);
    trace.x.push_back(x);
    trace.x_dot.push_back(k1.x_dot);
    const auto k2 = f(t + h / 2, x + h / 2 * k1.x_dot, v + h / 2 * k1.v_dot);
    const auto k3 = f(t + h / 2, x + h / 2 * k2.x_dot, v + h / 2 * k2.v_dot);
    const auto k4 = f(t + h, x + h * k3.x_dot, v + h * k3.v_dot);
    x += h / 6 * (k1.x_dot + 2 * k2.x_dot + 2 * k3.x_dot + k4.x_dot);
    v += h / 6 * (k1.v_dot + 2 * k2.v_dot + 2 * k3.v_dot + k4.v_dot);
    t += h;
  }
  return trace;
}

TEST(ValveDynamics, DefaultsComeFromTheTable) {
  const auto p = valve_dynamics_defaults<double>();
  EXPECT_DOUBLE_EQ(p.natural_frequency, 942.5);
  EXPECT_DOUBLE_EQ(p.slew_rate_limit, 700.0);  // paper Table 2
  const auto r = valve_dynamics_defaults<double>(kReportValveDynamicsParameters);
  EXPECT_DOUBLE_EQ(r.natural_frequency, 40.5);
  EXPECT_DOUBLE_EQ(r.damping_ratio, 0.989);
  EXPECT_DOUBLE_EQ(r.delay, 0.03);
}

// Small step (0.1): peak spool velocity ~ 0.1 wnv 0.46 ~ 45 1/s << Sr, away from the stops, so the
// response is the linear second-order one: overshoot exp(-zeta pi / sqrt(1 - zeta^2)) at
// t_p = pi / (wnv sqrt(1 - zeta^2)). With the constraints switched on they must not change it.
TEST(ValveDynamics, SmallStepMatchesSecondOrderOvershootAndPeakTime) {
  const auto p = valve_dynamics_defaults<double>();
  const double a = 0.1, h = 1e-6;
  for (bool constraints : {false, true}) {
    const Trace tr = simulate([&](double) { return a; }, p, {constraints, constraints}, 0.0, 0.04, h);
    std::size_t k = 0;
    for (std::size_t i = 0; i < tr.x.size(); ++i) if (tr.x[i] > tr.x[k]) k = i;
    const double z = p.damping_ratio, w = p.natural_frequency;
    const double overshoot = std::exp(-z * M_PI / std::sqrt(1 - z * z));
    const double t_peak = M_PI / (w * std::sqrt(1 - z * z));
    // RK4 at h = 1 us (wnv h = 6e-4) has a global error ~1e-12; the smooth clamp changes x_dot by
    // < eps_v^2/(4 (Sr - 30)) ~ 2e-3 1/s at most. Peak located to within the sample spacing h.
    EXPECT_NEAR(tr.x[k] / a - 1.0, overshoot, 1e-4) << "constraints " << constraints;
    EXPECT_NEAR(tr.t[k], t_peak, 2 * h) << "constraints " << constraints;
    EXPECT_NEAR(tr.x.back(), a, 1e-6);
  }
}

// The delay is applied by the caller: feeding u(t - D) shifts the response by exactly D.
TEST(ValveDynamics, DelayedInputShiftsTheResponse) {
  const auto p = valve_dynamics_defaults<double>();
  const double h = 1e-6, D = p.delay;
  const Trace tr = simulate([&](double t) { return t >= D ? 0.1 : 0.0; }, p, {}, 0.0, 0.01, h);
  const Trace ref = simulate([&](double) { return 0.1; }, p, {}, 0.0, 0.01, h);
  const std::size_t shift = static_cast<std::size_t>(std::lround(D / h));
  for (std::size_t i = 0; i < shift; ++i) ASSERT_EQ(tr.x[i], 0.0) << "moved before the delay at t = " << tr.t[i];
  // After the delay the two traces agree up to the sub-step placement of the step (one RK4 stage).
  for (std::size_t i = shift + 10; i < tr.x.size(); i += 97) EXPECT_NEAR(tr.x[i], ref.x[i - shift], 2e-5);
}

// Large step -0.9 -> +0.9: with wnv = 3000 rad/s the linear response would reach a spool velocity of
// 1.8 wnv 0.46 ~ 2.5e3 1/s, so the slew limit Sr = 700 1/s caps it and the travel is a ramp of slope Sr.
TEST(ValveDynamics, SlewLimitCapsSpoolVelocity) {
  auto p = valve_dynamics_defaults<double>();
  p.natural_frequency = 3000.0;
  const Trace tr = simulate([&](double) { return 0.9; }, p, {}, -0.9, 0.02, 1e-6);
  double max_rate = 0.0;
  for (double r : tr.x_dot) max_rate = std::max(max_rate, std::abs(r));
  // smooth_unit_saturation never exceeds the bound in magnitude (it is below it by <= eps_v / 2).
  EXPECT_LE(max_rate, p.slew_rate_limit * (1.0 + 1e-12));
  EXPECT_GT(max_rate, 0.999 * p.slew_rate_limit);  // the limit is reached, it is active
  // Mid-travel (x from -0.5 to 0.5) is a ramp at Sr: time = 1 / Sr.
  double t_a = -1, t_b = -1;
  for (std::size_t i = 0; i < tr.x.size(); ++i) {
    if (t_a < 0 && tr.x[i] >= -0.5) t_a = tr.t[i];
    if (t_b < 0 && tr.x[i] >= 0.5) t_b = tr.t[i];
  }
  EXPECT_NEAR(t_b - t_a, 1.0 / p.slew_rate_limit, 0.01 / p.slew_rate_limit);
  EXPECT_NEAR(tr.x.back(), 0.9, 1e-6);
}

// Step to u = 1.5: the spool rests against the end stop, never beyond it.
TEST(ValveDynamics, SaturationKeepsSpoolWithinFullStroke) {
  const auto p = valve_dynamics_defaults<double>();
  for (double target : {1.5, -1.5}) {
    const Trace tr = simulate([&](double) { return target; }, p, {}, 0.0, 0.05, 2e-6);
    double max_abs = 0.0;
    for (double x : tr.x) max_abs = std::max(max_abs, std::abs(x));
    EXPECT_LE(max_abs, 1.0);
    EXPECT_GT(std::abs(tr.x.back()), 0.999);  // rests at the stop (gate ~ 3 d^2/w^2 -> 0 slowly)
    EXPECT_EQ(std::signbit(tr.x.back()), std::signbit(target));
  }
  // Without the stop the same response overshoots beyond 1 (the test would detect a disabled stop).
  const Trace free = simulate([&](double) { return 1.5; }, p, {true, false}, 0.0, 0.05, 2e-6);
  EXPECT_NEAR(free.x.back(), 1.5, 1e-6);
}

TEST(ValveDynamics, GateValuesAndContinuity) {
  const double w = 0.02;
  EXPECT_EQ(end_stop_gate(-0.1, w), 0.0);
  EXPECT_EQ(end_stop_gate(0.0, w), 0.0);
  EXPECT_DOUBLE_EQ(end_stop_gate(0.01, w), 0.5);
  EXPECT_EQ(end_stop_gate(0.02, w), 1.0);
  EXPECT_NEAR(end_stop_gate(0.02 - 1e-9, w), 1.0, 1e-14);
}

// Jet derivatives against central finite differences on a grid that includes the stops (|x| = 1),
// the gate band edges (|x| = 1 - w), v = 0 and the slew corners v = +-Sr.
TEST(ValveDynamics, DerivativesMatchFiniteDifferencesOnGrid) {
  const auto p0 = valve_dynamics_defaults<double>();
  for (double x : {-1.01, -1.0, -0.99, -0.98, -0.5, 0.0, 0.3, 0.975, 0.98, 0.995, 1.0, 1.01}) {
    for (double v : {-1500.0, -700.0, -300.0, -1.0, 0.0, 1e-4, 200.0, 700.0, 1500.0}) {
      for (double u : {-1.2, 0.0, 0.7}) {
        auto f = [&](const auto* in, auto* out) {
          using T = std::remove_const_t<std::remove_pointer_t<decltype(in)>>;
          ValveDynamicsParams<T> p{in[3], in[4], T(p0.delay), in[5]};
          const auto d = valve_dynamics_derivative(in[0], in[1], in[2], p);
          // + v: x_dot is compared on the scale of the lag velocity v (its natural magnitude), so that
          // against an end stop, where x_dot ~ 1e-10, FD round-off is not compared with itself.
          out[0] = d.x_dot + in[2];
          out[1] = d.v_dot;
        };
        // Step 1e-6 * scale; the gate is C^1 (curvature jumps at 0 and w), so the FD error at a switch
        // is ~ h * |jump in g''| * v = 1e-6 * 0.02 * 1.5e4 * 1500 ~ 5e-4 relative to v: tolerance 1e-3.
        testing::expect_derivatives_match<6>(f, {u, x, v, p0.natural_frequency, p0.damping_ratio, p0.slew_rate_limit},
                                             {1.0, 0.02, 100.0, 600.0, 0.7, 700.0}, 2,
                                             "x=" + std::to_string(x) + " v=" + std::to_string(v), 1e-3);
      }
    }
  }
}

}  // namespace
}  // namespace hydroid
