// Tests of models/mechanics/boom_mechanism.h: geometry against the law of cosines, torque = r x F,
// virtual work, gravity, reachability of the report's step angles, derivatives.

#include "models/mechanics/boom_mechanism.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/support/derivative_check.h"

namespace hydroid {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(BoomMechanism, LengthMatchesLawOfCosines) {
  const auto p = boom_mechanism_defaults<double>();
  const double ra = std::hypot(-2.20, 0.55), rb = std::hypot(-0.55, 0.05);
  const double phi_a = std::atan2(0.55, -2.20), phi_b = std::atan2(0.05, -0.55);
  for (double deg : {-155.0, -115.0, -90.0, -50.0, -25.0, 0.0, 30.0}) {
    const double th = deg * kDeg;
    const double L = std::sqrt(ra * ra + rb * rb - 2.0 * ra * rb * std::cos(th + phi_b - phi_a));
    const auto k = cylinder_kinematics(th, 0.0, p);
    EXPECT_NEAR(k.length, L, 1e-12) << deg;
    EXPECT_NEAR(k.position, L - 1.75, 1e-12) << deg;
  }
  // Hand value at theta = -90 deg: B = R(-90)(-0.55, 0.05) = (0.05, 0.55), so AB = (2.25, 0): L = 2.25 m,
  // e = (1, 0), lever (r_B x e)_z = 0.05·0 - 0.55·1 = -0.55 m.
  const auto k = cylinder_kinematics(-90.0 * kDeg, 0.0, p);
  EXPECT_NEAR(k.B_x, 0.05, 1e-12);
  EXPECT_NEAR(k.B_y, 0.55, 1e-12);
  EXPECT_NEAR(k.length, 2.25, 1e-12);
  EXPECT_NEAR(k.unit_x, 1.0, 1e-12);
  EXPECT_NEAR(k.lever, -0.55, 1e-12);
}

TEST(BoomMechanism, ReportStepAnglesAreReachableWithinStroke) {
  const auto p = boom_mechanism_defaults<double>();
  const double stroke = 1.0;  // models/cylinder default
  for (double deg : {-50.0, -115.0}) {
    const auto k = cylinder_kinematics(deg * kDeg, 0.0, p);
    EXPECT_GT(k.position, 0.1) << deg;  // at least 0.1 m from either stop
    EXPECT_LT(k.position, stroke - 0.1) << deg;
    EXPECT_LT(k.lever, -0.4) << deg;    // healthy lever arm, far from a dead centre
  }
  EXPECT_NEAR(cylinder_kinematics(-50.0 * kDeg, 0.0, p).position, 0.137, 1e-3);
  EXPECT_NEAR(cylinder_kinematics(-115.0 * kDeg, 0.0, p).position, 0.728, 1e-3);
  // Extension turns the arm in: L decreases monotonically with theta over the working range.
  double prev = cylinder_kinematics(-155.0 * kDeg, 0.0, p).length;
  for (double deg = -154.0; deg <= -25.0; deg += 1.0) {
    const double L = cylinder_kinematics(deg * kDeg, 0.0, p).length;
    EXPECT_LT(L, prev) << deg;
    prev = L;
  }
}

TEST(BoomMechanism, TorqueIsCrossProductAndVirtualWorkHolds) {
  const auto p = boom_mechanism_defaults<double>();
  for (double deg : {-140.0, -115.0, -80.0, -50.0, -30.0}) {
    const double th = deg * kDeg, omega = 0.7, F = 4.0e4;
    const auto k = cylinder_kinematics(th, omega, p);
    // r_B x F e by components.
    const double tau = k.B_x * F * k.unit_y - k.B_y * F * k.unit_x;
    EXPECT_NEAR(cylinder_joint_torque(th, F, p), tau, 1e-9) << deg;
    // Virtual work: tau omega = F v.
    EXPECT_NEAR(cylinder_joint_torque(th, F, p) * omega, F * k.velocity, 1e-9 * F) << deg;
    // v = dL/dt: central difference of L over theta times omega (truncation ~h^2 L''' < 1e-10).
    const double h = 1e-6;
    const double dL = (cylinder_kinematics(th + h, 0.0, p).length - cylinder_kinematics(th - h, 0.0, p).length) / (2 * h);
    EXPECT_NEAR(k.velocity, dL * omega, 1e-8) << deg;
    // v is the unit vector dotted with the velocity of B (A is fixed): v_B = omega z x r_B.
    EXPECT_NEAR(k.velocity, k.unit_x * (-omega * k.B_y) + k.unit_y * (omega * k.B_x), 1e-12) << deg;
  }
}

TEST(BoomMechanism, GravityTorqueAndAcceleration) {
  const auto p = boom_mechanism_defaults<double>();
  // tau_g = -m g c_x cos(theta): zero with the arm hanging straight down, -m g c_x horizontal forward.
  EXPECT_NEAR(gravity_joint_torque(-90.0 * kDeg, p), 0.0, 1e-9);
  EXPECT_NEAR(gravity_joint_torque(0.0, p), -1100.0 * 9.80665 * 1.4, 1e-9);
  EXPECT_NEAR(gravity_joint_torque(-50.0 * kDeg, p), -1100.0 * 9.80665 * 1.4 * std::cos(50.0 * kDeg), 1e-9);
  // Without cylinder force the arm swings towards -90 deg.
  EXPECT_LT(arm_angular_acceleration(-50.0 * kDeg, 0.0, p), 0.0);
  EXPECT_GT(arm_angular_acceleration(-115.0 * kDeg, 0.0, p), 0.0);
  // Holding force: F = -tau_g / lever gives zero acceleration. At -50 deg: 9.92 kN m / -0.437 m = -22.7 kN
  // (the cylinder pulls, rod side pressurised).
  const double th = -50.0 * kDeg;
  const double F_hold = -gravity_joint_torque(th, p) / cylinder_kinematics(th, 0.0, p).lever;
  EXPECT_NEAR(arm_angular_acceleration(th, F_hold, p), 0.0, 1e-12);
  EXPECT_LT(F_hold, -2.0e4);
  EXPECT_GT(F_hold, -2.5e4);
  // Inertia consistent with a slender arm about the joint: I_J >= m |c|^2.
  EXPECT_GE(p.arm_inertia, p.arm_mass * p.arm_cg_x * p.arm_cg_x);
  for (const auto& row : kBoomMechanismParameters) {
    EXPECT_LE(row.lower, row.default_value) << row.name;
    EXPECT_GE(row.upper, row.default_value) << row.name;
  }
}

TEST(BoomMechanism, DerivativesMatchFiniteDifferencesOnGrid) {
  auto f = [](const auto* in, auto* out) {
    using T = std::decay_t<decltype(in[0])>;
    BoomMechanismParams<T> q{in[3], in[4], in[5], in[6], in[7], in[8], in[9], in[10], in[11]};
    const auto k = cylinder_kinematics(in[0], in[1], q);
    out[0] = k.length;
    out[1] = k.velocity;
    out[2] = cylinder_joint_torque(in[0], in[2], q);
    out[3] = arm_angular_acceleration(in[0], in[2], q);
  };
  for (double deg : {-150.0, -115.0, -90.0, -50.0, -28.0}) {
    for (double omega : {-1.0, 0.0, 0.4}) {
      for (double F : {-5e4, 0.0, 8e4}) {
        const std::array<double, 12> in{deg * kDeg, omega, F, -2.2, 0.55, -0.55, 0.05, 1.4, 0.0, 1100.0, 3100.0, 1.75};
        const std::array<double, 12> scale{1e-2, 1e-1, 1e4, 1.0, 1.0, 0.5, 0.5, 1.0, 1.0, 1e3, 1e3, 1.0};
        hydroid::testing::expect_derivatives_match<12>(f, in, scale, 4, "theta=" + std::to_string(deg));
      }
    }
  }
}

}  // namespace
}  // namespace hydroid
