// Tests of models/friction/lugre.h: steady sliding reproduces the static Stribeck map (algebraically
// and by integrating the bristle ODE), presliding is spring-like below breakaway, derivatives.

#include "models/friction/lugre.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iterator>
#include <string>

#include "tests/support/derivative_check.h"

namespace hydroid {
namespace {

// Classical RK4 on dz/dt = f(t, z); test-local, the step is chosen per test below its stability limit.
double rk4(const std::function<double(double, double)>& f, double z, double t0, double t1, double dt) {
  const int n = static_cast<int>(std::ceil((t1 - t0) / dt));
  const double h = (t1 - t0) / n;
  double t = t0;
  for (int i = 0; i < n; ++i) {
    const double k1 = f(t, z);
    const double k2 = f(t + 0.5 * h, z + 0.5 * h * k1);
    const double k3 = f(t + 0.5 * h, z + 0.5 * h * k2);
    const double k4 = f(t + h, z + h * k3);
    z += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    t += h;
  }
  return z;
}

TEST(LuGre, SteadyStateIsStaticMapAlgebraically) {
  const auto p = lugre_defaults<double>();
  const auto map = lugre_static_map(p);
  for (double v : {-0.3, -0.01, -1e-4, -1e-6, 0.0, 1e-6, 1e-4, 2e-3, 0.01, 0.3}) {
    const double z = lugre_steady_bristle(v, p);
    EXPECT_NEAR(lugre_bristle_rate(z, v, p), 0.0, 1e-15 + 1e-12 * std::abs(v)) << v;
    EXPECT_NEAR(lugre_force(z, v, p), friction_force(v, map, lugre_static_map_smoothing()), 1e-9 * p.static_force) << v;
  }
}

TEST(LuGre, IntegratedSteadySlidingReproducesStribeckMap) {
  // Constant velocity from z = 0: z -> z_ss with rate a = sigma0 |v| / g. Integrate over 15/a
  // (residual e^-15 = 3e-7 of the transient) with RK4 at h = 0.1/a (local error ~ (0.1)^5/120 of z).
  const auto p = lugre_defaults<double>();
  const auto map = lugre_static_map(p);
  for (double v : {1e-4, 1e-3, 5e-3, 0.01, 0.03, 0.2, -0.02}) {
    const double a = p.bristle_stiffness * std::abs(v) / stribeck_magnitude(v, map);
    const double z = rk4([&](double, double zz) { return lugre_bristle_rate(zz, v, p); }, 0.0, 0.0, 15.0 / a, 0.1 / a);
    // Tolerance: e^-15 of the transient (|F| <= Fs) -> 2.5e-3 N; use 0.01 N.
    EXPECT_NEAR(lugre_force(z, v, p), friction_force(v, map, lugre_static_map_smoothing()), 0.01) << "v = " << v;
  }
  // Hand value at v = vs: Fc + (Fs - Fc)/e + sigma2 vs = 6000 + 735.7589 + 200 (eps = 1e-6: sign error 5e-9).
  const double v = 0.01;
  const double a = p.bristle_stiffness * v / stribeck_magnitude(v, map);
  const double z = rk4([&](double, double zz) { return lugre_bristle_rate(zz, v, p); }, 0.0, 0.0, 15.0 / a, 0.1 / a);
  EXPECT_NEAR(lugre_force(z, v, p), 6935.7589, 0.01);
}

TEST(LuGre, PreslidingIsSpringLikeBelowBreakaway) {
  // Slow displacement ramp x = v t from rest (z = 0). With g ≈ const the bristle obeys
  // dz/dx = 1 - sigma0 z / g  =>  z = (g/sigma0)(1 - exp(-sigma0 x / g)),
  // F = g (1 - exp(-sigma0 x / g)) + sigma1 dz/dt + sigma2 v.
  auto p = lugre_defaults<double>();
  const double v = 1e-4;  // (v/vs)^2 = 1e-4: g = Fs - 0.2 N; |v|_eps error 5e-5 relative
  const double g = stribeck_magnitude(v, lugre_static_map(p));
  auto rate = [&](double, double zz) { return lugre_bristle_rate(zz, v, p); };
  const double x_break = g / p.bristle_stiffness;  // 80 um
  for (double fraction : {0.01, 0.1, 0.5}) {
    const double x = fraction * x_break;
    const double z = rk4(rate, 0.0, 0.0, x / v, 1e-3);
    const double expected_z = x_break * (1.0 - std::exp(-fraction));
    EXPECT_NEAR(z, expected_z, 1e-3 * expected_z) << fraction;
    const double force = lugre_force(z, v, p);
    const double expected = g * (1.0 - std::exp(-fraction)) + p.bristle_damping * lugre_bristle_rate(z, v, p) +
                            p.viscous_coefficient * v;
    EXPECT_NEAR(force, expected, 1e-3 * expected) << fraction;
    EXPECT_LT(force, p.static_force);
  }
  // Small displacements: secant stiffness F/x within 0.5 % of sigma0 (1 - e^-0.01)/0.01 = 0.995.
  const double x_small = 0.01 * x_break;
  const double z_small = rk4(rate, 0.0, 0.0, x_small / v, 1e-3);
  EXPECT_NEAR(p.bristle_stiffness * z_small / x_small, p.bristle_stiffness, 0.006 * p.bristle_stiffness);
  // Nearly reversible below breakaway: going +f·x_break and back, zeta = sigma0 z / g obeys
  // d zeta/d xi = 1 - zeta forward, -(1 + zeta) backward, so zeta_back = -(1 - e^-f)^2 exactly:
  // a residual of only ~f = 1 % of the excursion (thin hysteresis loop, spring-like).
  const double z_back =
      rk4([&](double, double zz) { return lugre_bristle_rate(zz, -v, p); }, z_small, 0.0, x_small / v, 1e-3);
  const double expected_back = -x_break * std::pow(1.0 - std::exp(-0.01), 2);
  EXPECT_NEAR(z_back, expected_back, 0.02 * std::abs(expected_back));
  EXPECT_LT(std::abs(z_back), 0.011 * z_small);
  // Far past breakaway the bristle saturates: F -> g(v) (sliding), z -> z_ss.
  const double z_far = rk4(rate, 0.0, 0.0, 20.0 * x_break / v, 1e-3);
  EXPECT_NEAR(z_far, lugre_steady_bristle(v, p), 1e-6 * x_break);
}

TEST(LuGre, TableAndDefaults) {
  const auto p = lugre_defaults<double>();
  EXPECT_EQ(std::string(kLuGreParameters[4].name), "bristle_stiffness");
  EXPECT_DOUBLE_EQ(p.bristle_stiffness, 1e8);
  EXPECT_EQ(std::size(kLuGreParameters), 6u);  // the fixed eps is LuGreSmoothing's, not a row
  EXPECT_DOUBLE_EQ(LuGreSmoothing{}.regularisation_velocity, 1e-6);
  for (const auto& row : kLuGreParameters) {
    EXPECT_LE(row.lower, row.default_value) << row.name;
    EXPECT_GE(row.upper, row.default_value) << row.name;
    EXPECT_GT(row.scale, 0.0) << row.name;
  }
}

// Derivatives in z, v and all six parameters against central differences over a grid including
// v = 0 and z = 0. Velocity scale 1e-7 (< eps = 1e-6) so the FD step resolves the smooth |v| at 0.
TEST(LuGre, DerivativesMatchFiniteDifferencesOnGrid) {
  auto f = [](const auto* in, auto* out) {
    using T = std::decay_t<decltype(in[0])>;
    LuGreParams<T> q{in[2], in[3], in[4], in[5], in[6], in[7]};  // eps = 1e-6, LuGreSmoothing{}
    out[0] = lugre_bristle_rate(in[0], in[1], q);
    out[1] = lugre_force(in[0], in[1], q);
  };
  for (double z : {-5e-5, 0.0, 2e-5, 8e-5}) {
    for (double v : {-0.2, -1e-3, -1e-6, 0.0, 1e-6, 1e-4, 0.01, 0.5}) {
      for (double s0 : {1e6, 1e8}) {
        const std::array<double, 8> x{z, v, 8e3, 6e3, 0.01, 2e4, s0, 1e5};
        const std::array<double, 8> scale{1e-6, std::max(1e-7, 0.1 * std::abs(v)), 1e4, 1e4, 1e-3, 1e4, s0, 1e5};
        hydroid::testing::expect_derivatives_match<8>(
            f, x, scale, 2, "z=" + std::to_string(z) + " v=" + std::to_string(v) + " s0=" + std::to_string(s0));
      }
    }
  }
}

}  // namespace
}  // namespace hydroid
