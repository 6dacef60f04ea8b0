// Tests of models/mechanics/joint_friction.h (paper Sec. 3.3).
#include "models/mechanics/joint_friction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/support/derivative_check.h"

namespace hydroid {
namespace {

double norm(const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

TEST(JointFriction, OpposesAngularVelocityWithConstantMagnitude) {
  const auto p = joint_friction_defaults<double>();
  const std::array<double, 3> w{0.3, -0.4, 0.0};  // |w| = 0.5 rad/s
  const auto tau = joint_friction_torque(w, 1e5, p);
  // Magnitude T0 within 0.5 (eps/|w|)^2 = 2e-6 relative; direction -w/|w|.
  EXPECT_NEAR(norm(tau), p.preload_torque, 2e-6 * p.preload_torque);
  EXPECT_NEAR(tau[0], -p.preload_torque * 0.6, 1e-4);
  EXPECT_NEAR(tau[1], p.preload_torque * 0.8, 1e-4);
  EXPECT_EQ(tau[2], 0.0);
  // At rest no torque (regularised stiction); small w: damper of slope T0/eps.
  const auto z = joint_friction_torque<double>({0.0, 0.0, 0.0}, 1e5, p);
  EXPECT_EQ(norm(z), 0.0);
  const auto s = joint_friction_torque<double>({1e-6, 0.0, 0.0}, 0.0, p);
  EXPECT_NEAR(s[0], -p.preload_torque / 1e-3 * 1e-6, 1e-6 * p.preload_torque * 1e-3);
}

TEST(JointFriction, ForceDependentIncrease) {
  const auto p = joint_friction_defaults<double>();
  const JointFrictionEffects on{true};
  // T0 + k_F |F|: 50 + 1e-3 * 2e5 = 250 N m (smooth |F| error eps_F^2 / (2|F|) * k_F ~ 2.5e-7 N m).
  EXPECT_NEAR(joint_friction_magnitude(-2e5, p, on), 250.0, 1e-6);
  EXPECT_DOUBLE_EQ(joint_friction_magnitude(-2e5, p), 50.0);
  const auto tau = joint_friction_torque<double>({0.0, 0.0, -2.0}, 2e5, p, on);
  EXPECT_NEAR(tau[2], 250.0, 1e-4);
}

TEST(JointFriction, DerivativesMatchFiniteDifferences) {
  const auto p0 = joint_friction_defaults<double>();
  for (bool force_dependent : {false, true}) {
    for (double wx : {-1.0, -1e-3, 0.0, 2e-4, 0.5}) {
      for (double F : {-1e5, 0.0, 3.0, 2e5}) {
        auto f = [&](const auto* in, auto* out) {
          using T = std::remove_const_t<std::remove_pointer_t<decltype(in)>>;
          JointFrictionParams<T> p{in[4], in[5]};
          const auto tau = joint_friction_torque<T>({in[0], in[1], in[2]}, in[3], p, {force_dependent});
          for (int i = 0; i < 3; ++i) out[i] = tau[i];
        };
        // The regularised direction has width 1e-3 rad/s >> FD step 1e-9 rad/s.
        testing::expect_derivatives_match<6>(f, {wx, 0.5 * wx, 0.0, F, p0.preload_torque, p0.force_coefficient},
                                             {1e-3, 1e-3, 1e-3, 1e4, 50.0, 1e-3}, 3,
                                             "wx " + std::to_string(wx) + " F " + std::to_string(F), 1e-5);
      }
    }
  }
}

}  // namespace
}  // namespace hydroid
