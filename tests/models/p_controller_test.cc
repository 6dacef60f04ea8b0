// Tests of models/control/p_controller.h.

#include "models/control/p_controller.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/derivative_check.h"

namespace hydroid {
namespace {

TEST(PController, LinearInsideAndSaturatedOutside) {
  PControllerParams<double> p{-8.0};
  // |Kp e| = 0.4: distance 0.6 from the corners, error < eps^2/(4·0.6) = 4.2e-5.
  EXPECT_NEAR(p_controller_output(-1.0, -0.95, p), 0.4, 5e-5);
  EXPECT_NEAR(p_controller_output(-0.95, -1.0, p), -0.4, 5e-5);
  EXPECT_EQ(p_controller_output(-1.0, -1.0, p), 0.0);
  // Step -50 deg -> -115 deg: e = -65 deg, Kp e = 9.08: u = 1 (error < 1e-4/(4·8.08)).
  const double deg = M_PI / 180.0;
  EXPECT_NEAR(p_controller_output(-115.0 * deg, -50.0 * deg, p), 1.0, 1e-5);
  EXPECT_NEAR(p_controller_output(-50.0 * deg, -115.0 * deg, p), -1.0, 1e-5);
  for (double e = -3.0; e <= 3.0; e += 0.01) {
    const double u = p_controller_output(e, 0.0, p);
    EXPECT_LE(std::abs(u), 1.0) << e;
  }
  const auto d = p_controller_defaults<double>();
  EXPECT_NEAR(d.proportional_gain, -0.14025 * 180.0 / M_PI, 1e-3);
}

TEST(PController, DerivativesMatchFiniteDifferences) {
  auto f = [](const auto* in, auto* out) {
    using T = std::decay_t<decltype(in[0])>;
    PControllerParams<T> q{in[2]};
    out[0] = p_controller_output(in[0], in[1], q);
  };
  // |Kp e| <= 1.5: linear range and both corners. Deep in saturation (|Kp e| >> 1) the derivative is
  // ~eps^2/(4 d^2) and its double value is rounding noise of smooth_positive; asserted small below.
  for (double e : {-0.1875, -0.125, -0.1, 0.0, 0.05, 0.125, 0.1875}) {
    for (double kp : {-8.0, -2.0, 4.0}) {
      hydroid::testing::expect_derivatives_match<3>(f, {-1.0 + e, -1.0, kp}, {1e-2, 1e-2, 1.0}, 1, "e");
    }
  }
  using J = ceres::Jet<double, 1>;
  const J u = p_controller_output(J(-1.5), J(-1.0, 0), PControllerParams<J>{J(-8.0)});
  EXPECT_TRUE(std::isfinite(u.v[0]));
  EXPECT_LT(std::abs(u.v[0]), 1e-4);  // exact: Kp · eps^2/36 = 2.2e-5 at distance 3 from the corner
}

}  // namespace
}  // namespace hydroid
