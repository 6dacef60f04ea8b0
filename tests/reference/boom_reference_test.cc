// The boom reference against values derived by hand from the report's laws: the linear opening
// tables and orifice flows at a point between knots, the static holding pressures (hydraulic torque
// against gravity with g = 9.81, from the law of cosines), the continuity of the creeping rest state
// (flow drawn from the supply minus flow returned = the net piston displacement), the oil column's
// natural frequency (hydraulic stiffness of chamber plus hose, kinematics, gravity), and the P
// controller: no steady error with a tight valve, and a transport delay that shifts the closed-loop
// response by D.

#include "tests/reference/boom_reference.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/reference/dormand_prince.h"

namespace hydroid::reference {
namespace {

const double kTheta0 = -50.0 * M_PI / 180.0;

/// Law of cosines for the cylinder: L^2 = |a|^2 + |b|^2 - 2 |a||b| cos(theta + angle(b) - angle(a)).
struct Cosines {
  double a = std::hypot(-2.20, 0.55), b = std::hypot(-0.55, 0.05);
  double offset = std::atan2(0.05, -0.55) - std::atan2(0.55, -2.20);
  double length(double theta) const { return std::sqrt(a * a + b * b - 2 * a * b * std::cos(theta + offset)); }
  double slope(double theta) const { return a * b * std::sin(theta + offset) / length(theta); }
};

HeldCommand constant(double value) {
  HeldCommand c;
  c.period = 0.004;
  c.samples = {value};
  return c;
}

TEST(BoomReference, LinearOpeningAndOrificeFlowBetweenKnots) {
  const BoomReference rig({}, {}, false);
  // x = 0.3: P->A table halfway between 0.0329 (x = 0.2) and 0.1003 (x = 0.4); A->T closed (x >= 0);
  // without null leakage the floor 5.86e-4 maps to 0: shape = (o - floor) / (1 - floor).
  const double shape = (0.5 * (0.0329 + 0.1003) - 5.86e-4) / (1.0 - 5.86e-4);
  const auto q = rig.valve_flows(0.3, 2.0e7, 2.0e5, 1.0e7, 5.0e6);
  EXPECT_NEAR(q[0], 7.0e-4 * shape * std::sqrt((2.0e7 - 1.0e7) / 5.0e5), 1e-15);
  // B->T: table halfway between 0.0347 and 0.1102, floor 0.00115; P->B closed.
  const double shape_BT = (0.5 * (0.0347 + 0.1102) - 0.00115) / (1.0 - 0.00115);
  EXPECT_NEAR(q[1], -6.667e-4 * shape_BT * std::sqrt((5.0e6 - 2.0e5) / 5.0e5), 1e-15);
  // With the leakage floor as parameter (valve_null_leakage on), the table's own values return; the
  // closed A->T path leaks at its floor 0.00115.
  const BoomReference leaky({}, {"valve_null_leakage"}, false);
  EXPECT_NEAR(leaky.valve_flows(0.3, 2.0e7, 2.0e5, 1.0e7, 5.0e6)[0],
              7.0e-4 * 0.5 * (0.0329 + 0.1003) * std::sqrt((2.0e7 - 1.0e7) / 5.0e5) -
                  6.667e-4 * 0.00115 * std::sqrt((1.0e7 - 2.0e5) / 5.0e5),
              1e-15);
}

// Tight valve, no leakage: the chambers' oil is trapped; the rest state is the force balance
// F dL/dtheta = m g c_x cos(theta) (the cylinder pulls: dL/dtheta < 0) nearest to the start
// pA = pB = p_b (minimum-norm Newton): pA = p_b + A_A lambda, pB = p_b - A_B lambda.
TEST(BoomReference, RestStateHoldsTheArmAgainstGravity) {
  BoomReference rig({}, {}, false);
  const HeldCommand u = constant(0.0);
  rig.set_command(&u);
  rig.set_interval(0.0, 0.004);
  const std::vector<double> s = rig.rest_state();
  const Cosines geometry;
  const double force = 1100.0 * 9.81 * 1.40 * std::cos(kTheta0) / geometry.slope(kTheta0);
  EXPECT_NEAR(rig.cylinder_length(kTheta0)[1], geometry.slope(kTheta0), 1e-12);
  const double AA = 7.854e-3, AB = 5.027e-3, pb = 2.0e5 + 0.2 * (2.0e7 - 2.0e5);
  const double lambda = (force - (AA - AB) * pb) / (AA * AA + AB * AB);
  EXPECT_LT(force, 0.0);
  EXPECT_NEAR(s[BoomReference::kPA], pb + AA * lambda, 1e-3);
  EXPECT_NEAR(s[BoomReference::kPB], pb - AB * lambda, 1e-3);
  EXPECT_NEAR(s[BoomReference::kPHA], s[BoomReference::kPA], 1e-3);
  EXPECT_NEAR(s[BoomReference::kPP], 2.0e7, 1e-3);
  EXPECT_DOUBLE_EQ(s[BoomReference::kTheta], kTheta0);
  EXPECT_NEAR(s[BoomReference::kOmega], 0.0, 1e-15);
}

// Null leakage on: at rest the leaks cannot hold the load, the arm creeps at a constant rate, and
// continuity of the whole circuit gives q_S - q_T = A_A v - A_B v (the oil the piston displaces).
TEST(BoomReference, CreepingRestStateConservesOil) {
  BoomReference rig({}, {"valve_null_leakage", "internal_leakage"}, false);
  const HeldCommand u = constant(0.0);
  rig.set_command(&u);
  rig.set_interval(0.0, 0.004);
  const std::vector<double> s = rig.rest_state();
  std::vector<double> ds(BoomReference::kStates), out(rig.output_names().size());
  rig.derivatives(0.0, s.data(), ds.data());
  for (int i : {BoomReference::kPP, BoomReference::kPHA, BoomReference::kPHB, BoomReference::kPA, BoomReference::kPB})
    EXPECT_LT(std::abs(ds[static_cast<std::size_t>(i)]), 1e-2) << i;  // Pa/s
  EXPECT_LT(std::abs(ds[BoomReference::kOmega]), 1e-6);
  rig.outputs(0.0, s.data(), out.data());
  const double v = out[1], q_S = out[10], q_T = out[11];
  EXPECT_GT(std::abs(v), 1e-6);  // creeps
  EXPECT_NEAR(q_S - q_T, (7.854e-3 - 5.027e-3) * v, 1e-12);
}

// Oil column: trapped chambers A, B (each with its hose: capacitance V/B + V_h/B_h) make a spring
// k_h = A_A^2 / C_A + A_B^2 / C_B on the piston; about the joint, I w^2 = k_h L'^2 - F0 L'' - dtau_g/dtheta.
TEST(BoomReference, OilColumnRingsAtTheHandDerivedFrequency) {
  BoomReference rig({}, {}, false);
  const HeldCommand u = constant(0.0);
  rig.set_command(&u);
  rig.set_interval(0.0, 1e9);
  std::vector<double> s = rig.rest_state();
  const Cosines g;
  const double B = 1.5e9, AA = 7.854e-3, AB = 5.027e-3, y0 = g.length(kTheta0) - 1.75;
  const double C_A = (5.5e-4 + AA * y0) / B + 9.0e-4 / B, C_B = (5.5e-4 + AB * (1.0 - y0)) / B + 9.0e-4 / B;
  const double k_h = AA * AA / C_A + AB * AB / C_B;
  const double L1 = g.slope(kTheta0), h = 1e-5;
  const double L2 = (g.slope(kTheta0 + h) - g.slope(kTheta0 - h)) / (2 * h);
  const double F0 = 1100.0 * 9.81 * 1.40 * std::cos(kTheta0) / L1;
  const double dtau_g = 1100.0 * 9.81 * 1.40 * std::sin(kTheta0);
  const double f_hand = std::sqrt((k_h * L1 * L1 - F0 * L2 - dtau_g) / 3200.0) / (2.0 * M_PI);

  s[BoomReference::kOmega] = 1e-4;  // a small kick: amplitude ~ 2e-6 rad, linear
  AdaptiveOptions o;
  o.rel_tolerance = 1e-10;
  DormandPrince dp([&](double t, const double* y, double* dy) { rig.derivatives(t, y, dy); }, rig.state_scales(), o);
  std::vector<double> crossings;
  double t = 0.0, previous = 0.0;
  for (int k = 0; k < 10000; ++k, t += 1e-4) {
    dp.integrate(t, t + 1e-4, s);
    const double now = s[BoomReference::kTheta] - kTheta0;
    if (previous < 0.0 && now >= 0.0) crossings.push_back(t + 1e-4 * previous / (previous - now));
    previous = now;
  }
  ASSERT_GE(crossings.size(), 5u);
  const double f_sim = static_cast<double>(crossings.size() - 1) / (crossings.back() - crossings.front());
  EXPECT_NEAR(f_sim, f_hand, 2e-3 * f_hand) << "hand " << f_hand << " Hz";
}

/// Closed loop, tight valve: theta_ref steps by -5 deg at 0.2 s; angle after `seconds`.
std::vector<double> closed_loop_response(const std::set<std::string>& effects, double seconds, double dt) {
  BoomReference rig({}, effects, true);
  HeldCommand ref;
  ref.period = 0.004;
  for (int k = 0; k * ref.period <= seconds + 1e-9; ++k)
    ref.samples.push_back(k * ref.period < 0.2 ? kTheta0 : kTheta0 - 5.0 * M_PI / 180.0);
  rig.set_command(&ref);
  rig.set_interval(0.0, ref.period);
  std::vector<double> s = rig.rest_state();
  rig.accepted_step(0.0, s.data());
  AdaptiveOptions o;
  o.max_step = rig.max_step();
  DormandPrince dp([&](double t, const double* y, double* dy) { rig.derivatives(t, y, dy); }, rig.state_scales(), o);
  std::vector<double> theta{s[BoomReference::kTheta]};
  // The delayed reference jumps at 0.2 + D: integrate in pieces that end there too.
  for (double t = 0.0; t < seconds - 1e-12; t += dt) {
    std::vector<double> cuts{t, t + dt};
    for (double b : {0.2, 0.2 + 0.03})
      if (b > t && b < t + dt) cuts.insert(cuts.end() - 1, b);
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      rig.set_interval(cuts[i], cuts[i + 1]);
      dp.integrate(cuts[i], cuts[i + 1], s, [&](double tt, const double* y) { rig.accepted_step(tt, y); });
    }
    theta.push_back(s[BoomReference::kTheta]);
  }
  return theta;
}

// Only x = 0 closes a tight valve, so the P controller's steady error is 0: the error decays
// geometrically (no offset) and is below 5 % of the step after 4 s.
TEST(BoomReference, ClosedLoopHasNoSteadyErrorWithATightValve) {
  const double step = -5.0 * M_PI / 180.0;
  const std::vector<double> theta = closed_loop_response({}, 4.0, 0.01);
  const double ref = kTheta0 + step;
  const double e3 = std::abs(theta[300] - ref), e4 = std::abs(theta.back() - ref);
  EXPECT_LT(e4, 0.05 * std::abs(step));
  EXPECT_LT(e4, 0.7 * e3);  // still decaying: no steady offset
}

// The delayed controller output (history of theta) moves the response by D = 30 ms: the angle first
// departs 1e-4 rad from theta_0 D later than without the delay (to one output step of 1 ms).
TEST(BoomReference, ClosedLoopDelayShiftsTheResponse) {
  auto departure = [](const std::vector<double>& theta) {
    for (std::size_t k = 0; k < theta.size(); ++k)
      if (std::abs(theta[k] - kTheta0) > 1e-4) return 1e-3 * static_cast<double>(k);
    return -1.0;
  };
  const double t_plain = departure(closed_loop_response({}, 0.5, 1e-3));
  const double t_delayed = departure(closed_loop_response({"transport_delay"}, 0.5, 1e-3));
  EXPECT_NEAR(t_delayed - t_plain, 0.03, 1.5e-3);
}

}  // namespace
}  // namespace hydroid::reference
