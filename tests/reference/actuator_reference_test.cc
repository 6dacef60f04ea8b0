// The actuator reference against values derived by hand from the paper's laws: the rest state for
// every effect set; the steady velocity of a constant spool opening against viscous friction
// (A v = Kv x sqrt((Ps - Pr - dp)/2), dp = b v / A); the oil column's natural frequency with the
// pushrod's mass (3-mass eigenproblem with Kh = 2 B A^2 / V, eq. A23); the spool held below its end
// stop and below the slew limit; the junction pressures of the losses (eqs. 14-15); the overlap law.

#include "tests/reference/actuator_reference.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "tests/reference/dormand_prince.h"

namespace hydroid::reference {
namespace {

/// The command 0 until t_step, then `value`, at 2 kHz.
HeldCommand step_command(double t_step, double value, double duration) {
  HeldCommand c;
  c.period = 5e-4;
  for (int k = 0; k * c.period <= duration + 1e-9; ++k) c.samples.push_back(k * c.period < t_step ? 0.0 : value);
  return c;
}

/// Integrates the rig sample by sample; `each(t, state)` after every sample interval.
template <typename F>
void run(ActuatorReference& rig, const HeldCommand& c, double duration, F each) {
  rig.set_command(&c);
  rig.set_interval(0.0, c.period);
  std::vector<double> s = rig.rest_state();
  AdaptiveOptions o;
  o.rel_tolerance = 1e-9;
  DormandPrince dp([&](double t, const double* y, double* dy) { rig.derivatives(t, y, dy); }, rig.state_scales(), o);
  for (double t = 0.0; t < duration - 1e-12; t += c.period) {
    rig.set_interval(t, t + c.period);
    dp.integrate(t, t + c.period, s);
    each(t + c.period, s);
  }
}

TEST(ActuatorReference, RestStateIsStationaryForEveryEffect) {
  for (const std::string& effect : ActuatorReference::supported_effects()) {
    ActuatorReference rig({}, {effect, "valve_null_leakage"});
    const HeldCommand c = step_command(1.0, 0.0, 0.01);
    rig.set_command(&c);
    rig.set_interval(0.0, c.period);
    const std::vector<double> s = rig.rest_state();
    std::vector<double> ds(ActuatorReference::kStates);
    rig.derivatives(0.0, s.data(), ds.data());
    const auto scales = rig.state_scales();
    for (std::size_t i = 0; i < ds.size(); ++i) EXPECT_LT(std::abs(ds[i]) / scales[i], 1e-9) << effect << " state " << i;
    // The bridge p1 = p2 = (pa + Pr)/2; with the accumulator the relief holds pa = Ps + (Qp - q_s0)/K_r
    // above Ps, q_s0 = 2 Kv x_n sqrt(pa - p1) the null leakage's supply flow (fixed point by hand).
    double pa = 275e5;
    if (effect == "supply_pressure_drop")
      for (int it = 0; it < 50; ++it) pa = 275e5 + (0.01 / 7.0 - 2.0 * 4.3e-6 * 1e-3 * std::sqrt(0.5 * (pa - 5e5))) / 1e-6;
    EXPECT_NEAR(s[ActuatorReference::kP1], 0.5 * (pa + 5e5), 1e-3) << effect;
  }
}

TEST(ActuatorReference, SteadyVelocityOfAConstantOpening) {
  const double b = 2e5, x = 0.05, A = 127e-4, Kv = 4.3e-6, Ps = 275e5, Pr = 5e5;
  ActuatorReference rig({{"friction.viscous_coefficient", b}}, {"viscous_friction"});
  const HeldCommand c = step_command(0.01, x, 1.6);
  double mean = 0.0;
  int count = 0;
  run(rig, c, 1.6, [&](double t, const std::vector<double>& s) {
    if (t > 1.4) {
      mean += s[ActuatorReference::kYaDot];
      ++count;
    }
  });
  mean /= count;
  double v = 0.0;  // fixed point of A v = Kv x sqrt((Ps - Pr - b v / A) / 2)
  for (int it = 0; it < 100; ++it) v = Kv * x * std::sqrt((Ps - Pr - b * v / A) / 2.0) / A;
  EXPECT_NEAR(mean, v, 1e-4 * v);
}

// Closed valve (x = 0, no leakage): p1, p2 trapped, Kh = B A^2 (1/v1 + 1/v2) = 2 B A^2 / V on the
// piston; piston Mp -- 2 Kp -- pushrod 40 kg -- 2 Kp -- table Mt (stiff pushrod 2e10 N/m). The lowest
// eigenfrequency of K - w^2 M against the rings of the pressure difference.
TEST(ActuatorReference, OilColumnWithThePushrodMass) {
  const double B = 1.25e9, A = 127e-4, V = 720e-6, Kp2 = 2.0 * 2.0e10;
  const double Kh = 2.0 * B * A * A / V;
  Eigen::Matrix3d K;
  K << Kh + Kp2, -Kp2, 0.0, -Kp2, 2.0 * Kp2, -Kp2, 0.0, -Kp2, Kp2;
  const Eigen::Vector3d M(150.0, 40.0, 11800.0);
  const Eigen::Matrix3d Mi = M.cwiseInverse().cwiseSqrt().asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(Mi * K * Mi);
  const double f_hand = std::sqrt(eig.eigenvalues()[0]) / (2.0 * M_PI);

  ActuatorReference rig({}, {});
  const HeldCommand c = step_command(10.0, 0.0, 1.0);
  rig.set_command(&c);
  rig.set_interval(0.0, 1e9);
  std::vector<double> s = rig.rest_state();
  for (int i : {ActuatorReference::kYaDot, ActuatorReference::kYrDot, ActuatorReference::kYtDot}) s[static_cast<std::size_t>(i)] = 1e-4;
  s[ActuatorReference::kYaDot] = 2e-4;  // a kick of the piston against the others
  AdaptiveOptions o;
  o.rel_tolerance = 1e-10;
  DormandPrince dp([&](double t, const double* y, double* dy) { rig.derivatives(t, y, dy); }, rig.state_scales(), o);
  std::vector<double> crossings;
  double previous = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double t = 1e-4 * k;
    dp.integrate(t, t + 1e-4, s);
    const double now = s[ActuatorReference::kP1] - s[ActuatorReference::kP2];
    if (previous < 0.0 && now >= 0.0) crossings.push_back(t + 1e-4 * previous / (previous - now));
    previous = now;
  }
  ASSERT_GE(crossings.size(), 10u);
  const double f_sim = static_cast<double>(crossings.size() - 1) / (crossings.back() - crossings.front());
  EXPECT_NEAR(f_sim, f_hand, 2e-3 * f_hand) << "hand " << f_hand << " Hz";
}

TEST(ActuatorReference, SpoolStopsAtItsEndStop) {
  ActuatorReference rig({}, {});
  const HeldCommand c = step_command(0.002, 2.0, 0.05);
  double highest = 0.0, last = 0.0;
  run(rig, c, 0.05, [&](double, const std::vector<double>& s) {
    highest = std::max(highest, s[ActuatorReference::kX]);
    last = s[ActuatorReference::kX];
  });
  EXPECT_LE(highest, 1.0 + 1e-9);
  EXPECT_GT(last, 1.0 - 1e-6);
}

TEST(ActuatorReference, SlewLimitBoundsTheSpoolSpeed) {
  const double Sr = 100.0;
  ActuatorReference rig({{"valve.slew_rate_limit", Sr}}, {"slew_rate_limit"});
  const HeldCommand c = step_command(0.002, 0.8, 0.03);
  double fastest = 0.0, previous = 0.0, reached = -1.0;
  run(rig, c, 0.03, [&](double t, const std::vector<double>& s) {
    fastest = std::max(fastest, (s[ActuatorReference::kX] - previous) / c.period);
    previous = s[ActuatorReference::kX];
    if (reached < 0.0 && s[ActuatorReference::kX] >= 0.5) reached = t;
  });
  EXPECT_LE(fastest, Sr * (1.0 + 1e-9));
  EXPECT_GT(fastest, 0.99 * Sr);
  EXPECT_NEAR(reached - 0.002, 0.5 / Sr, 1.5e-3);  // at the limit from the start, but for the lag's ramp-up
}

// Both lands of each port open (null opening 0.02 at x = 0.3) with the losses: at each port's
// junction the valve flow equals the loss flow Kl phi(pv - p) (eqs. 14-15,
// Kl = (1/Kb^2 + 1/Kf^2)^(-1/2)); every pressure drop here is far above the laminar core.
TEST(ActuatorReference, LossJunctionBalancesValveAndLossFlows) {
  const ActuatorReference rig({{"valve.null_opening", 0.02}}, {"pressure_losses", "valve_null_leakage"});
  const double pa = 275e5, p1 = 1.6e7, p2 = 1.1e7, Pr = 5e5, Kv = 4.3e-6, x = 0.3;
  const auto f = rig.valve_flows(x, pa, p1, p2);
  const double Kl = 1.0 / std::sqrt(1.0 / (3.78e-6 * 3.78e-6) + 1.0 / (2.52e-6 * 2.52e-6));
  const double Ka = Kv * std::hypot(x, 0.02), Kb = Kv * 0.02;
  auto root = [](double dp) {
    EXPECT_GT(std::abs(dp), 5e4);
    return std::copysign(std::sqrt(std::abs(dp)), dp);
  };
  EXPECT_NEAR(f.q1, Kl * root(f.pv1 - p1), 1e-12);
  EXPECT_NEAR(f.q1, Ka * root(pa - f.pv1) - Kb * root(f.pv1 - Pr), 1e-12);
  EXPECT_NEAR(f.q2, Kl * root(p2 - f.pv2), 1e-12);
  EXPECT_NEAR(f.q2, Ka * root(f.pv2 - Pr) - Kb * root(pa - f.pv2), 1e-12);
  EXPECT_GT(f.pv1, p1 + 1e6);  // flow into side 1 drops pressure across the losses (tens of bar here)
  EXPECT_LT(f.pv2, p2 - 1e6);
}

TEST(ActuatorReference, OverlapIsARoundedDeadBand) {
  const ActuatorReference rig({{"valve.overlap", 0.04}}, {"valve_overlap"});
  EXPECT_DOUBLE_EQ(rig.effective_opening(0.009), 0.0);                // inside L/4
  EXPECT_NEAR(rig.effective_opening(0.02), 0.01 * 0.01 / 0.04, 1e-15);  // (|x| - L/4)^2 / L
  EXPECT_NEAR(rig.effective_opening(-0.5), -0.48, 1e-15);               // x - L/2 beyond 3L/4
}

}  // namespace
}  // namespace hydroid::reference
