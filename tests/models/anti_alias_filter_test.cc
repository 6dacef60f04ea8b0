// The sampled first-order anti-alias filter (models/sensor/anti_alias_filter.h) against the
// continuous filter's closed-form responses: exact (to rounding) on a ramp, whose first-order hold
// is the ramp itself; on a sine within the first-order hold's error as the filter weighs it;
// on a jittered clock as on a uniform one; identity without a filter; Jet derivatives carried.

#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <cmath>
#include <random>
#include <vector>

#include "models/sensor/anti_alias_filter.h"

namespace hydroid {
namespace {

TEST(AntiAliasFilter, TimeConstantOfTheCorner) {
  EXPECT_NEAR(anti_alias_time_constant(400.0), 3.9788735772973836e-4, 1e-18);
  EXPECT_EQ(anti_alias_time_constant(0.0), 0.0);
}

TEST(AntiAliasFilter, RampFromRestIsTheContinuousResponseExactly) {
  // y = r t from z(0) = 0: z(t) = r (t - tau (1 - exp(-t / tau))); after the transient a delay of tau.
  const double tau = anti_alias_time_constant(400.0), r = 3.0e8;  // 3000 bar/s
  AntiAliasFilter<double> f(tau);
  for (int k = 0; k <= 250; ++k) {
    const double t = k / 250.0;
    const double z = f(r * t, t);
    const double exact = r * (t - tau * (-std::expm1(-t / tau)));
    EXPECT_NEAR(z, exact, 1e-12 * r) << "t = " << t;
  }
}

TEST(AntiAliasFilter, SineWithinTheFirstOrderHoldErrorOnAJitteredClock) {
  // y = A sin(w t) from z(0) = 0:
  //   z(t) = A / (1 + (w tau)^2) (sin w t - w tau cos w t + w tau exp(-t / tau)).
  // The filter sees y linear between samples; s before a sample that interpolation is off by at
  // most A w^2 s (h - s) / 2 <= A w^2 h s / 2, and the filter weighs s by exp(-s / tau) / tau (mean
  // tau), so the output is off by at most A w^2 h tau / 2.
  const double tau = anti_alias_time_constant(800.0), A = 1e6, w = 2.0 * M_PI * 10.0;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  for (bool jittered : {false, true}) {
    AntiAliasFilter<double> f(tau);
    const double h0 = 1.0 / 400.0;
    double worst = 0.0, t = 0.0, h_max = 0.0;
    for (int k = 0; k <= 400; ++k) {
      const double z = f(A * std::sin(w * t), t);
      const double exact =
          A / (1.0 + w * w * tau * tau) * (std::sin(w * t) - w * tau * std::cos(w * t) + w * tau * std::exp(-t / tau));
      worst = std::max(worst, std::abs(z - exact));
      const double h = h0 * (1.0 + (jittered ? jitter(rng) : 0.0));
      h_max = std::max(h_max, h);
      t += h;
    }
    EXPECT_LE(worst, A * w * w * h_max * tau / 2.0) << (jittered ? "jittered" : "uniform");
    // and the filter matters: ignored, the error would be its lag, ~A w tau.
    EXPECT_GT(A * w * tau, 10.0 * worst) << (jittered ? "jittered" : "uniform");
  }
}

TEST(AntiAliasFilter, WithoutAFilterTheOutputPassesUnchanged) {
  AntiAliasFilter<double> f(0.0);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(f(std::sin(k * 1.0), k * 1e-3), std::sin(k * 1.0));
}

TEST(AntiAliasFilter, JetDerivativesAreThoseOfTheLinearFilter) {
  // A linear filter of a * g(t): d/da of the output is the filter of g.
  using J = ceres::Jet<double, 1>;
  const double tau = 1e-3;
  AntiAliasFilter<J> fj(tau);
  AntiAliasFilter<double> fd(tau);
  const J a(2.0, 0);
  for (int k = 0; k <= 50; ++k) {
    const double t = k * 5e-4, g = std::cos(30.0 * t);
    const J z = fj(a * g, t);
    const double filtered_g = fd(g, t);
    EXPECT_NEAR(z.a, 2.0 * filtered_g, 1e-14);
    EXPECT_NEAR(z.v[0], filtered_g, 1e-14);
  }
}

}  // namespace
}  // namespace hydroid
