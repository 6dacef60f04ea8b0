// The reference simulators' adaptive integrator against ODEs with known solutions: the error follows
// the tolerance, the step controller shrinks the step where the solution turns sharply and keeps an
// explicitly stable step on a stiff mode, and every call ends exactly at its end time.

#include "tests/reference/dormand_prince.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hydroid::reference {
namespace {

double decay_error(double tolerance) {
  AdaptiveOptions o;
  o.rel_tolerance = tolerance;
  o.max_step = 1.0;
  DormandPrince dp([](double, const double* y, double* dy) { dy[0] = -y[0]; }, {1.0}, o);
  std::vector<double> y{1.0};
  dp.integrate(0.0, 5.0, y);
  return std::abs(y[0] - std::exp(-5.0));
}

// y' = -y from 1 (state scale 1, so the tolerance is absolute ~ rel_tolerance): the global error at
// t = 5 is below the tolerance and falls with it (by ~10^3 for 10^3, a 5th-order method with local
// extrapolation; asserted: at least 100).
TEST(DormandPrince, ExponentialDecayErrorFollowsTheTolerance) {
  const double e6 = decay_error(1e-6), e9 = decay_error(1e-9);
  EXPECT_LT(e6, 1e-6);
  EXPECT_LT(e9, 1e-9);
  EXPECT_LT(e9, e6 / 100.0);
}

// y'' = -w^2 y over 10 periods of 10 Hz: phase and amplitude of the analytic cos(w t) to 1e-6.
TEST(DormandPrince, HarmonicOscillatorOverTenPeriods) {
  const double w = 2.0 * M_PI * 10.0;
  AdaptiveOptions o;
  o.rel_tolerance = 1e-10;
  DormandPrince dp(
      [w](double, const double* y, double* dy) {
        dy[0] = y[1];
        dy[1] = -w * w * y[0];
      },
      {1.0, w}, o);
  std::vector<double> y{1.0, 0.0};
  std::vector<double> ends;
  for (int k = 0; k < 100; ++k) {  // 100 calls of 10 ms, as the recorder integrates sample to sample
    dp.integrate(0.01 * k, 0.01 * (k + 1), y, [&](double t, const double*) { ends.push_back(t); });
    EXPECT_DOUBLE_EQ(ends.back(), 0.01 * (k + 1));  // each call lands exactly on its end
  }
  EXPECT_NEAR(y[0], std::cos(w * 1.0), 1e-6);
  EXPECT_NEAR(y[1], -w * std::sin(w * 1.0), 1e-6 * w);
  for (std::size_t i = 1; i < ends.size(); ++i) EXPECT_GT(ends[i], ends[i - 1]);
}

// y' = tanh((t - 0.5) / 1e-4): a kink smoothed over 0.1 ms. Solution y = 1e-4 ln cosh((t - 0.5)/1e-4)
// + const; the controller must take steps well below 1e-4 s there and stay accurate.
TEST(DormandPrince, SharpTurnIsResolvedByRejectingSteps) {
  const double w = 1e-4;
  AdaptiveOptions o;
  o.rel_tolerance = 1e-9;
  o.max_step = 0.1;
  DormandPrince dp([w](double t, const double*, double* dy) { dy[0] = std::tanh((t - 0.5) / w); }, {1.0}, o);
  auto exact = [w](double t) {
    const double z = std::abs(t - 0.5) / w;  // ln cosh z = z + ln((1 + e^-2z)/2), stable for large z
    return w * (z + std::log1p(std::exp(-2.0 * z)) - std::log(2.0));
  };
  std::vector<double> y{exact(0.0)};
  dp.integrate(0.0, 1.0, y);
  EXPECT_NEAR(y[0], exact(1.0), 1e-8);
  EXPECT_GT(dp.statistics().rejected, 0);
  EXPECT_LT(dp.statistics().smallest_step, w);
  EXPECT_GT(dp.statistics().largest_step, 100.0 * w);
}

// y' = -1e4 y: the accuracy asks for large steps once the transient has decayed, stability bounds
// them at |h lambda| ~ 3.3 (the method's real stability limit); the controller settles there.
TEST(DormandPrince, StiffModeStaysStable) {
  AdaptiveOptions o;
  o.rel_tolerance = 1e-6;
  o.max_step = 1.0;
  DormandPrince dp([](double, const double* y, double* dy) { dy[0] = -1e4 * y[0]; }, {1.0}, o);
  std::vector<double> y{1.0};
  dp.integrate(0.0, 1.0, y);
  EXPECT_LT(std::abs(y[0]), 1e-6);
  EXPECT_LT(dp.statistics().largest_step, 3.4e-4 * 1.5);  // a step above the limit would be rejected
  EXPECT_GT(dp.statistics().accepted, 1000);
}

}  // namespace
}  // namespace hydroid::reference
