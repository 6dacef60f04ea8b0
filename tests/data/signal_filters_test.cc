// Zero-phase Butterworth (liquid-dsp design), central differences and Savitzky-Golay against
// analytic responses: the bilinear, pre-warped Butterworth magnitude, a sine that keeps its phase,
// polynomials differentiated exactly, and white-noise gains measured on random noise.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>

#include "ident/data/signal_filters.h"

namespace hydroid {
namespace {

constexpr double pi = 3.14159265358979323846;

/// Analytic |H| of the forward-backward pair, written from the design equations (not the sections):
/// one pass 1 / (1 + (tan(pi f/fs) / tan(pi f1/fs))^(2n)) in power; tan(pi f1/fs) =
/// tan(pi fc/fs) / (sqrt(2) - 1)^(1/(2n)).
double analytic_zero_phase(int n, double fc, double fs, double f) {
  const double w1 = std::tan(pi * fc / fs) / std::pow(std::sqrt(2.0) - 1.0, 1.0 / (2 * n));
  return 1.0 / (1.0 + std::pow(std::tan(pi * f / fs) / w1, 2 * n));
}

std::vector<double> sampled(std::size_t n, double fs, const std::function<double(double)>& f) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = f(static_cast<double>(i) / fs);
  return x;
}

TEST(ZeroPhaseButterworth, MagnitudeMatchesTheBilinearPrewarpedButterworth) {
  // The prototype poles come from liquid in float (6e-8 relative); the bilinear map and sections
  // are double, so |H| is off by ~1e-7. 1e-6 absolute still catches a wrong order, cut-off or
  // pre-warp (those change |H| near fc by > 1e-3).
  const double fs = 1000.0;
  for (const int n : {1, 2, 3, 4, 6, 8}) {
    for (const double fc : {5.0, 30.0, 200.0}) {
      const ZeroPhaseButterworth filter = design_zero_phase_butterworth(n, fc, fs);
      ASSERT_EQ(filter.sections.size(), static_cast<std::size_t>((n + 1) / 2));
      EXPECT_NEAR(zero_phase_magnitude(filter, fc), 1.0 / std::sqrt(2.0), 1e-6) << "n " << n << " fc " << fc;
      for (const double ratio : {0.0, 0.1, 0.5, 0.9, 1.0, 1.2, 2.0}) {
        const double f = ratio * fc;
        if (f >= fs / 2) continue;
        EXPECT_NEAR(zero_phase_magnitude(filter, f), analytic_zero_phase(n, fc, fs, f), 1e-6)
            << "n " << n << " fc " << fc << " f " << f;
      }
    }
  }
}

TEST(ZeroPhaseButterworth, ASineKeepsItsPhaseAndIsScaledByTheMagnitude) {
  // 20 Hz through the 4th-order 30 Hz pair: gain analytic_zero_phase(4, 30, 1000, 20), phase zero.
  // After the dropped transient (decayed to 1e-4 of its start, start at most ~1) the output must be
  // gain * sin within 2e-4 of the unit amplitude; a phase lag of 1 sample would give 0.13.
  const double fs = 1000.0, f = 20.0;
  const ZeroPhaseButterworth filter = design_zero_phase_butterworth(4, 30.0, fs);
  const std::vector<double> x = sampled(3000, fs, [&](double t) { return std::cos(2 * pi * f * t + 0.3); });
  const std::vector<double> y = filter_zero_phase(filter, x);
  const double gain = analytic_zero_phase(4, 30.0, fs, f);
  const std::size_t drop = filter.transient_samples;
  EXPECT_GT(drop, 50u);    // slowest pole of a 4th-order 33.5 Hz pass: tau ~ 12 samples, 9.2 tau
  EXPECT_LT(drop, 200u);
  double worst = 0.0;
  for (std::size_t i = drop; i + drop < x.size(); ++i) worst = std::max(worst, std::abs(y[i] - gain * x[i]));
  EXPECT_LT(worst, 2e-4);
}

TEST(ZeroPhaseButterworth, RefusesOrdersAndCutoffsOutsideTheDesignRange) {
  EXPECT_THROW(design_zero_phase_butterworth(0, 10.0, 1000.0), std::invalid_argument);
  EXPECT_THROW(design_zero_phase_butterworth(9, 10.0, 1000.0), std::invalid_argument);
  EXPECT_THROW(design_zero_phase_butterworth(4, 500.0, 1000.0), std::invalid_argument);
  EXPECT_THROW(design_zero_phase_butterworth(4, -1.0, 1000.0), std::invalid_argument);
}

TEST(CentralDifference, DerivativesOfASineMatchTheAnalyticOnesWithTheStatedError) {
  // Five-point stencil: relative error k (w h)^4 / 30 = 3e-8 at 5 Hz, 1 kHz; the 30 Hz filter's gain
  // at 5 Hz is 1 - 3e-14. Away from the ends the k-th derivative must match within 1e-6 relative.
  // Near the ends (after the dropped transient) the rest of the edge transient adds: it starts from
  // the curvature jump of the odd reflection, 2 w^2 A, has frequency ~ f1 = 33.5 Hz, and is decayed
  // to 1e-4, so its k-th derivative is below 1e-4 * 2 (f1 / f)^(k - 2) relative (k >= 2; 2e-4 for k = 1).
  const double fs = 1000.0, f = 5.0, w = 2 * pi * f;
  const ZeroPhaseButterworth filter = design_zero_phase_butterworth(4, 30.0, fs);
  const std::vector<double> y = filter_zero_phase(filter, sampled(4000, fs, [&](double t) { return std::sin(w * t); }));
  for (const int order : {1, 2, 3}) {
    const std::vector<double> d = central_difference_derivative(y, 1.0 / fs, order);
    const std::size_t drop = filter.transient_samples + central_difference_lost_per_order * order;
    double worst_inside = 0.0, worst_edges = 0.0;
    for (std::size_t i = drop; i + drop < d.size(); ++i) {
      const double t = static_cast<double>(i) / fs;
      const double exact = std::pow(w, order) * std::sin(w * t + order * pi / 2);
      const double error = std::abs(d[i] - exact) / std::pow(w, order);
      if (i >= 2 * drop && i + 2 * drop < d.size()) worst_inside = std::max(worst_inside, error);
      worst_edges = std::max(worst_edges, error);
    }
    EXPECT_LT(worst_inside, 1e-6) << "order " << order;
    EXPECT_LT(worst_edges, 2e-4 * std::max(1.0, std::pow(filter.single_pass_cutoff / f, order - 2))) << "order " << order;
  }
}

TEST(SavitzkyGolay, DifferentiatesPolynomialsUpToItsOrderExactly) {
  // p(t) = 2 - 3 t + 0.5 t^2 + 4 t^3 at h = 0.01: derivatives 0..3 exact to rounding, which grows
  // as 1 / h^d (values ~30 times weights ~ 1 / h^d): 1e-12 / h^d relative.
  const double h = 0.01;
  auto p = [](double t) { return 2.0 - 3.0 * t + 0.5 * t * t + 4.0 * t * t * t; };
  const std::vector<double> x = sampled(200, 1.0 / h, p);
  for (const int window : {5, 11, 31}) {
    for (int d = 0; d <= 3; ++d) {
      const std::vector<double> y = apply_centred_fir(savitzky_golay_weights(window, 3, d, h), x);
      const std::size_t m = static_cast<std::size_t>(window - 1) / 2;
      for (std::size_t i = m; i + m < x.size(); ++i) {
        const double t = static_cast<double>(i) * h;
        const double expected = d == 0 ? p(t) : d == 1 ? -3.0 + t + 12.0 * t * t : d == 2 ? 1.0 + 24.0 * t : 24.0;
        ASSERT_NEAR(y[i], expected, 1e-12 / std::pow(h, d) * (1.0 + std::abs(expected))) << window << " d " << d;
      }
    }
  }
  // A quartic term is not followed by a cubic fit: its second derivative is off.
  const std::vector<double> quartic = sampled(100, 1.0 / h, [](double t) { return t * t * t * t; });
  const std::vector<double> d2 = apply_centred_fir(savitzky_golay_weights(11, 3, 2, h), quartic);
  EXPECT_GT(std::abs(d2[50] - 12.0 * 0.5 * 0.5), 1e-3);
}

TEST(SavitzkyGolay, DerivativeOfASineWithinTheTaylorBound) {
  // Cubic fit over 31 samples (T = 15 ms) of sin(2 pi 2 t): the first neglected Taylor term gives a
  // relative derivative error ~ (w T)^4 / 120 = 1e-5; 1e-4 relative is the stated tolerance.
  const double fs = 1000.0, w = 2 * pi * 2.0;
  const std::vector<double> x = sampled(2000, fs, [&](double t) { return std::sin(w * t); });
  const std::vector<double> v = apply_centred_fir(savitzky_golay_weights(31, 3, 1, 1.0 / fs), x);
  double worst = 0.0;
  for (std::size_t i = 15; i + 15 < x.size(); ++i) {
    worst = std::max(worst, std::abs(v[i] - w * std::cos(w * static_cast<double>(i) / fs)) / w);
  }
  EXPECT_LT(worst, 1e-4);
}

TEST(SavitzkyGolay, RefusesEvenWindowsAndOrdersTheWindowCannotCarry) {
  EXPECT_THROW(savitzky_golay_weights(10, 3, 1, 1.0), std::invalid_argument);
  EXPECT_THROW(savitzky_golay_weights(5, 5, 1, 1.0), std::invalid_argument);
  EXPECT_THROW(savitzky_golay_weights(7, 2, 3, 1.0), std::invalid_argument);
}

TEST(WhiteNoiseGain, MatchesTheStandardDeviationOfFilteredRandomNoise) {
  // 200 000 samples of unit white noise: the sample std of the output is within ~0.5 % (a few
  // 1/sqrt(2 N_eff), N_eff reduced by the filter's correlation) of sqrt(sum h^2).
  std::mt19937 random(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> noise(200000);
  for (double& e : noise) e = normal(random);
  const double fs = 1000.0;
  const ZeroPhaseButterworth filter = design_zero_phase_butterworth(4, 30.0, fs);
  auto velocity = [&](const std::vector<double>& x) {
    return central_difference_derivative(filter_zero_phase(filter, x), 1.0 / fs, 1);
  };
  const std::size_t drop = filter.transient_samples + 2;
  const double gain = white_noise_gain(velocity, 2 * drop + 8);
  const std::vector<double> out = velocity(noise);
  double sum = 0.0, sum2 = 0.0;
  std::size_t count = 0;
  for (std::size_t i = drop; i + drop < out.size(); ++i, ++count) {
    sum += out[i];
    sum2 += out[i] * out[i];
  }
  const double mean = sum / count;
  const double std = std::sqrt(sum2 / count - mean * mean);
  EXPECT_NEAR(std / gain, 1.0, 0.02);
  // Moving average of 5 (Savitzky-Golay order 0): exactly 1/sqrt(5).
  const std::vector<double> average = savitzky_golay_weights(5, 0, 0, 1.0);
  EXPECT_NEAR(white_noise_gain([&](const std::vector<double>& x) { return apply_centred_fir(average, x); }, 3),
              1.0 / std::sqrt(5.0), 1e-12);
}

}  // namespace
}  // namespace hydroid
