// Tests of models/mechanics/actuator_compliance.h (paper eqs. (25)-(29)).
#include "models/mechanics/actuator_compliance.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <complex>
#include <string>

#include "tests/support/derivative_check.h"

namespace hydroid {
namespace {

using Complex = std::complex<double>;
using State = ActuatorMechanicsState<double>;

// The model is linear: x' = A x + b fh. Extract A and b from the derivative function itself.
void linear_form(const ActuatorComplianceParams<double>& p, const ActuatorComplianceEffects& e, Eigen::Matrix<double, 6, 6>& A,
                 Eigen::Matrix<double, 6, 1>& b) {
  for (int j = 0; j < 6; ++j) {
    State s{};
    s[j] = 1.0;
    const State d = actuator_mechanics_derivative(s, 0.0, p, e);
    for (int i = 0; i < 6; ++i) A(i, j) = d[i];
  }
  const State d = actuator_mechanics_derivative(State{}, 1.0, p, e);
  for (int i = 0; i < 6; ++i) b(i) = d[i];
}

Eigen::Matrix<Complex, 6, 1> response(const ActuatorComplianceParams<double>& p, const ActuatorComplianceEffects& e, double w) {
  Eigen::Matrix<double, 6, 6> A;
  Eigen::Matrix<double, 6, 1> b;
  linear_form(p, e, A, b);
  const Eigen::Matrix<Complex, 6, 6> M = Complex(0, w) * Eigen::Matrix<Complex, 6, 6>::Identity() - A.cast<Complex>();
  return M.partialPivLu().solve(b.cast<Complex>());
}

// The time-domain equations reproduce the paper's transfer functions (25) and (28) at every
// frequency (relative 1e-9: LU round-off on a matrix with entries spanning 1e-2..1e7).
TEST(ActuatorCompliance, MatchesPaperTransferFunctions) {
  const auto p = actuator_compliance_defaults<double>();
  for (double f_hz : {1.0, 10.0, 35.0, 120.0, 400.0}) {
    const double w = 2 * M_PI * f_hz;
    const Complex s(0, w);
    const auto X = response(p, {}, w);
    const Complex ym = -1.0 / (p.body_mass * s * s + p.mount_damping * s + p.mount_stiffness);  // (25), fh = 1
    EXPECT_LT(std::abs(X(kYm) - ym), 1e-9 * std::abs(ym)) << f_hz;
    const Complex cp = p.pushrod_damping * s + p.pushrod_stiffness;
    const Complex ya = cp / (p.piston_mass * s * s + cp) * (1.0 / cp + X(kYt));  // (28)
    EXPECT_LT(std::abs(X(kYa) - ya), 1e-9 * std::abs(ya)) << f_hz;
    // (26): ya - yt = ft / (Cp s + Kp); (A1): ft = Mt s^2 yt.
    const Complex ft = p.table_mass_share * s * s * X(kYt);
    EXPECT_LT(std::abs(X(kYa) - X(kYt) - ft / cp), 1e-9 * std::abs(ft / cp)) << f_hz;
    // Velocities are s times positions.
    EXPECT_LT(std::abs(X(kYaDot) - s * X(kYa)), 1e-9 * std::abs(s * X(kYa))) << f_hz;
  }
  // Low frequency: everything moves with the table, the mount deflects by -fh/Km.
  const auto X = response(p, {}, 2 * M_PI * 0.01);
  EXPECT_NEAR(std::abs(X(kYm)), 1.0 / p.mount_stiffness, 1e-6 / p.mount_stiffness);
}

// Momentum: the only external force is the mount's, so d/dt (Mc ym' + Mp ya' + Mt yt') = -(Km ym + Cm ym').
TEST(ActuatorCompliance, MomentumBalance) {
  const auto p = actuator_compliance_defaults<double>();
  const State s{1e-5, -2e-3, 3e-3, 0.2, 2.9e-3, 0.18};
  for (double fh : {0.0, 1e5, -3e5}) {
    const State d = actuator_mechanics_derivative(s, fh, p);
    const double dp = p.body_mass * d[kYmDot] + p.piston_mass * d[kYaDot] + p.table_mass_share * d[kYtDot];
    EXPECT_NEAR(dp, -mount_force(s, p), 1e-9 * std::abs(fh) + 1e-6);
    EXPECT_DOUBLE_EQ(relative_piston_motion(s)[0], 3e-3 - 1e-5);  // (29)
  }
  // Rigid mount and rigid pushrod: a single mass Mp + Mt driven by fh.
  const State r = actuator_mechanics_derivative(State{}, 1e5, p, {false, false});
  EXPECT_DOUBLE_EQ(r[kYmDot], 0.0);
  EXPECT_DOUBLE_EQ(r[kYaDot], 1e5 / (p.piston_mass + p.table_mass_share));
  EXPECT_DOUBLE_EQ(r[kYtDot], r[kYaDot]);
}

TEST(ActuatorCompliance, DerivativesMatchFiniteDifferences) {
  const auto p0 = actuator_compliance_defaults<double>();
  auto f = [&](const auto* in, auto* out) {
    using T = std::remove_const_t<std::remove_pointer_t<decltype(in)>>;
    ActuatorComplianceParams<T> p{in[7], in[8], in[9], in[10], in[11], in[12], in[13]};
    const ActuatorMechanicsState<T> s{in[0], in[1], in[2], in[3], in[4], in[5]};
    const auto d = actuator_mechanics_derivative(s, in[6], p);
    for (int i = 0; i < 6; ++i) out[i] = d[i];
  };
  testing::expect_derivatives_match<14>(
      f, {1e-5, -2e-3, 3e-3, 0.2, 2.9e-3, 0.18, 1e5, p0.mount_stiffness, p0.mount_damping, p0.body_mass, p0.piston_mass,
          p0.pushrod_stiffness, p0.pushrod_damping, p0.table_mass_share},
      {1e-5, 1e-2, 1e-3, 0.1, 1e-3, 0.1, 1e5, 1e9, 3e4, 800, 150, 2e9, 4e4, 1e4}, 6, "compliance", 1e-6);
}

}  // namespace
}  // namespace hydroid
