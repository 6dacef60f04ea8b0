// Tests of models/friction/friction.h: limits of the Stribeck map, symmetry, the asymmetric
// variant, the table, and Jet derivatives against finite differences (including v = 0).

#include "models/friction/friction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iterator>
#include <string>

#include "tests/support/derivative_check.h"

namespace hydroid {
namespace {

FrictionParams<double> test_params() {
  FrictionParams<double> p;
  p.static_force = 8000.0;
  p.coulomb_force = 6000.0;
  p.stribeck_velocity = 0.01;
  p.viscous_coefficient = 2.0e4;
  return p;
}

TEST(Friction, ZeroAtRestAndOdd) {
  const auto p = test_params();
  EXPECT_EQ(friction_force(0.0, p), 0.0);
  for (double v : {1e-5, 1e-3, 0.004, 0.05, 0.3}) {
    EXPECT_DOUBLE_EQ(friction_force(-v, p), -friction_force(v, p)) << "v = " << v;
  }
}

TEST(Friction, ApproachesStaticForceJustAboveZero) {
  // v = 0+ limit: with eps = 1e-5 m/s and v = 2e-4 m/s = 20 eps = 0.02 vs the smooth sign error is
  // 0.5 (1/20)^2 = 1.25e-3 (-10 N), the Stribeck drop (Fs - Fc)(1 - exp(-4e-4)) = -0.8 N, the viscous
  // part b v = +4 N: |F - Fs| < 12 N.
  const auto p = test_params();
  const double v = 2e-4;
  EXPECT_NEAR(friction_force(v, p, FrictionSmoothing{1e-5}), p.static_force, 12.0);
  // With the default eps = 1e-3 the same velocity lies in the creep band: 0 < F < Fs.
  EXPECT_LT(friction_force(v, p), p.static_force);
  EXPECT_GT(friction_force(v, p), 0.0);
}

TEST(Friction, HighSpeedIsCoulombPlusViscous) {
  // v = 0.5 m/s = 50 vs: exp(-2500) = 0; sign error 0.5 (1e-3/0.5)^2 = 2e-6 -> 0.012 N.
  const auto p = test_params();
  const double v = 0.5;
  EXPECT_NEAR(friction_force(v, p), p.coulomb_force + p.viscous_coefficient * v, 0.05);
  EXPECT_NEAR(friction_force(-v, p), -(p.coulomb_force + p.viscous_coefficient * v), 0.05);
}

TEST(Friction, StribeckValueByHand) {
  // v = vs: g = Fc + (Fs - Fc) e^-1 = 6000 + 2000 * 0.36787944 = 6735.7589 N;
  // s = 0.01 / sqrt(1e-4 + 1e-6) = 0.99503719; F = 6702.3314 + 200 = 6902.3314 N.
  const auto p = test_params();
  EXPECT_NEAR(stribeck_magnitude(0.01, p), 6735.7589, 1e-3);
  EXPECT_NEAR(friction_force(0.01, p), 6735.7589 * 0.99503719 + 200.0, 1e-2);
  EXPECT_DOUBLE_EQ(stribeck_magnitude(0.0, p), p.static_force);
}

TEST(Friction, SlopeAtZeroIsStaticOverEpsPlusViscous) {
  const auto p = test_params();
  auto f = [&](const auto* in, auto* out) {
    using T = std::decay_t<decltype(in[0])>;
    FrictionParams<T> q{T(p.static_force), T(p.coulomb_force), T(p.stribeck_velocity), T(p.viscous_coefficient)};
    out[0] = friction_force(in[0], q);
  };
  ceres::Jet<double, 1> v(0.0, 0);
  ceres::Jet<double, 1> out;
  f(&v, &out);
  const double eps = FrictionSmoothing{}.regularisation_velocity;
  EXPECT_NEAR(out.v[0], p.static_force / eps + p.viscous_coefficient, 1e-6);
}

TEST(Friction, AsymmetricUsesBranchPerDirection) {
  AsymmetricFrictionParams<double> a;
  a.positive = test_params();
  a.negative = test_params();
  a.negative.static_force = 5000.0;
  a.negative.coulomb_force = 3000.0;
  a.negative.viscous_coefficient = 1.0e4;
  const double v = 0.5;  // (1 - w) = 0.25 (eps/v)^2 = 1e-6: branch mixing < 0.02 N
  EXPECT_NEAR(friction_force(v, a), 6000.0 + 2.0e4 * v, 0.05);
  EXPECT_NEAR(friction_force(-v, a), -(3000.0 + 1.0e4 * v), 0.05);
  EXPECT_EQ(friction_force(0.0, a), 0.0);
  // Identical branches reproduce the symmetric map exactly.
  AsymmetricFrictionParams<double> same{test_params(), test_params()};
  for (double x : {-0.2, -1e-3, 0.0, 3e-4, 0.07}) EXPECT_NEAR(friction_force(x, same), friction_force(x, test_params()), 1e-9);
}

TEST(Friction, TableMatchesStructAndIsConsistent) {
  const auto d = friction_defaults<double>();
  EXPECT_EQ(std::string(kFrictionParameters[0].name), "static_force");
  EXPECT_EQ(std::size(kFrictionParameters), 4u);  // the fixed eps is FrictionSmoothing's, not a row
  EXPECT_DOUBLE_EQ(d.static_force, kFrictionParameters[0].default_value);
  EXPECT_DOUBLE_EQ(FrictionSmoothing{}.regularisation_velocity, 1e-3);
  EXPECT_GE(d.static_force, d.coulomb_force);  // report: Fc is 10-40 % below Fs
  EXPECT_LE(d.coulomb_force, 0.9 * d.static_force);
  EXPECT_GE(d.coulomb_force, 0.6 * d.static_force);
  for (const auto& row : kFrictionParameters) {
    EXPECT_LE(row.lower, row.default_value) << row.name;
    EXPECT_GE(row.upper, row.default_value) << row.name;
    EXPECT_GT(row.scale, 0.0) << row.name;
  }
  const double x[4] = {1.0, 2.0, 3.0, 4.0};
  const auto q = params_from_block(kFrictionFields<double>, x);
  EXPECT_EQ(q.coulomb_force, 2.0);
  EXPECT_EQ(q.viscous_coefficient, 4.0);
}

// Grid over velocity (including v = 0 and the regularisation band) and parameters: finite values
// and Jet derivatives (w.r.t. v and all four parameters) equal to central differences. The FD step is
// 1e-6 of the scale; scales are chosen below the curvature scale (eps, vs) so the FD truncation error
// (~ h^2 f''') stays below the 1e-5 relative tolerance.
TEST(Friction, DerivativesMatchFiniteDifferencesOnGrid) {
  auto symmetric = [](const auto* in, auto* out) {
    using T = std::decay_t<decltype(in[0])>;
    FrictionParams<T> q{in[1], in[2], in[3], in[4]};  // eps = 1e-3, FrictionSmoothing{}
    out[0] = friction_force(in[0], q);
  };
  auto asymmetric = [](const auto* in, auto* out) {
    using T = std::decay_t<decltype(in[0])>;
    AsymmetricFrictionParams<T> q;
    q.positive = {in[1], in[2], in[3], in[4]};
    q.negative = {T(0.7) * in[1], T(0.6) * in[2], T(2.0) * in[3], T(0.5) * in[4]};
    out[0] = friction_force(in[0], q);
  };
  for (double v : {-0.5, -0.02, -1e-3, -1e-4, 0.0, 1e-4, 1e-3, 0.01, 0.3}) {
    for (double fs : {1e3, 1.6e4}) {
      for (double vs : {2e-3, 0.05}) {
        for (double b : {0.0, 5e4}) {
          const std::array<double, 5> x{v, fs, 0.7 * fs, vs, b};
          const std::array<double, 5> scale{1e-3, 1e4, 1e4, vs, 1e4};
          const std::string what = "v=" + std::to_string(v) + " Fs=" + std::to_string(fs) + " vs=" + std::to_string(vs);
          hydroid::testing::expect_derivatives_match<5>(symmetric, x, scale, 1, "symmetric " + what);
          hydroid::testing::expect_derivatives_match<5>(asymmetric, x, scale, 1, "asymmetric " + what);
        }
      }
    }
  }
}

}  // namespace
}  // namespace hydroid
