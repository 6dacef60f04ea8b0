// Welch H1 estimator on a known linear system: the valve model x = V(s) u (second-order lag +
// delay, eq. 17), simulated in the time domain by exact discretisation (actuator_simulation.h)
// with white output noise. The estimate must lie within the coherence-based bounds of Bendat &
// Piersol, and those bounds must be calibrated (about 68 % of errors inside 1σ).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "ident/frequency/frf.h"
#include "tests/frequency/actuator_simulation.h"

namespace hydroid {
namespace {

using frequency::FrfEstimate;
using frequency::FrfOptions;

constexpr double kSamplePeriod = 1.0 / 4096.0;
constexpr int kOversample = 8;  // h = 1/32768 s; the delay 131/65536 s is a whole number of h/2

struct ErrorStatistics {
  std::size_t samples = 0;       ///< magnitude and phase errors counted separately
  std::size_t within_1 = 0, beyond_3 = 0;
  double worst = 0.0;            ///< largest error in units of its sigma
};

/// Magnitude (relative) and phase (rad) errors against the true V(jw), in units of the estimate's
/// own 1σ, over lines with coherence > 0.9 and f in [f_lo, f_hi].
ErrorStatistics compare_with_truth(const FrfEstimate& e, const linear::ValveDynamicsParams<double>& v, double f_lo,
                                   double f_hi) {
  ErrorStatistics s;
  for (std::size_t k = 0; k < e.frf.size(); ++k) {
    const double f = e.frf.frequency[k];
    if (f < f_lo || f > f_hi || e.frf.coherence[k] <= 0.9) continue;
    const auto t = linear::valve_response(2.0 * M_PI * f, v);
    const std::complex<double> truth(t.re, t.im);
    const std::complex<double> ratio = e.frf.response[k] / truth;
    const double sigma = e.frf.relative_sigma[k];
    for (double err : {std::abs(std::abs(ratio) - 1.0) / sigma, std::abs(std::arg(ratio)) / sigma}) {
      ++s.samples;
      if (err <= 1.0) ++s.within_1;
      if (err > 3.0) ++s.beyond_3;
      s.worst = std::max(s.worst, err);
    }
  }
  return s;
}

testing::SimulatedRecord simulate_valve(std::size_t n, unsigned long long seed, double rms, double f_hi) {
  const auto truth = testing::table2_truth();
  const std::vector<double> u_half =
      testing::pink_noise(2 * kOversample * n, kSamplePeriod / (2 * kOversample), 0.2, f_hi, rms, seed);
  return testing::simulate_actuator(truth, u_half, kSamplePeriod, kOversample);
}

TEST(FrfEstimate, WelchH1WithinCoherenceBoundsOnSecondOrderLagWithDelay) {
  const auto truth = testing::table2_truth();
  auto rec = simulate_valve(1 << 17, 11, 0.1, 800.0);  // 32 s
  // Spool sensor noise: white, 0.002 (normalised), so coherence falls from ~1 at low frequency
  // to well below 0.9 above ~300 Hz where |V| and the pink input are small.
  testing::add_noise(rec.x, 0.002, 12);
  const FrfEstimate e = frequency::estimate_frf(rec.u, rec.x, kSamplePeriod);
  ASSERT_TRUE(e.ok) << e.reason;
  // Automatic segment: largest power of two with >= 8 averages at 50 % overlap: 16384 (15 segments).
  EXPECT_EQ(e.segment_length, 16384u);
  EXPECT_EQ(e.segments, 15u);
  // Welch's correction for Hann at 50 % overlap: n_d = n / (1 + 2 (1 - 1/n) 0.1667^2) ≈ n / 1.05.
  EXPECT_NEAR(e.frf.averages, 15.0 / (1.0 + 2.0 * (14.0 / 15.0) * std::pow(1.0 / 6.0, 2)), 0.05);
  EXPECT_NEAR(e.frf.frequency.front(), 4096.0 / 16384.0, 1e-12);

  const ErrorStatistics s = compare_with_truth(e, truth.valve, 0.5, 1000.0);
  ASSERT_GT(s.samples, 1000u);
  // Normal errors: 0.27 % beyond 3σ, 68 % within 1σ. eps is a first-order formula for n_d = 14,
  // so allow 1 % beyond 3σ, none beyond 6σ, and 55-80 % within 1σ.
  EXPECT_LE(double(s.beyond_3), 0.01 * double(s.samples)) << "beyond 3 sigma: " << s.beyond_3 << " of " << s.samples;
  EXPECT_LT(s.worst, 6.0);
  const double inside = double(s.within_1) / double(s.samples);
  EXPECT_GT(inside, 0.55);
  EXPECT_LT(inside, 0.80);
  RecordProperty("lines_compared", int(s.samples / 2));
  RecordProperty("fraction_within_1_sigma_x1000", int(1000 * inside));

  // Coherence falls where the noise dominates: it must drop below 0.9 somewhere above 300 Hz.
  double min_high = 1.0;
  for (std::size_t k = 0; k < e.frf.size(); ++k)
    if (e.frf.frequency[k] > 300.0 && e.frf.frequency[k] < 800.0) min_high = std::min(min_high, e.frf.coherence[k]);
  EXPECT_LT(min_high, 0.9);
}

TEST(FrfEstimate, RectangularWindowAndOtherOverlapStillWithinBounds) {
  const auto truth = testing::table2_truth();
  auto rec = simulate_valve(1 << 16, 21, 0.1, 800.0);
  testing::add_noise(rec.x, 0.002, 22);
  FrfOptions o;
  o.window = frequency::Window::rectangular;
  o.overlap = 0.0;
  o.segment_length = 4096;
  const FrfEstimate e = frequency::estimate_frf(rec.u, rec.x, kSamplePeriod, o);
  ASSERT_TRUE(e.ok) << e.reason;
  EXPECT_EQ(e.segments, 16u);
  EXPECT_NEAR(e.frf.averages, 16.0, 1e-12);  // no overlap: independent segments
  // The rectangular window leaks; V(s) is smooth (no sharp resonance), so leakage stays below the
  // noise over 1-300 Hz.
  const ErrorStatistics s = compare_with_truth(e, truth.valve, 1.0, 300.0);
  ASSERT_GT(s.samples, 300u);
  EXPECT_LE(double(s.beyond_3), 0.02 * double(s.samples));
  EXPECT_LT(s.worst, 6.0);
}

TEST(FrfEstimate, PeriodicModeIsLeakageFree) {
  // Periodic pink noise (period 4096 samples) on the same system; 10 periods, first skipped.
  const auto truth = testing::table2_truth();
  const std::size_t period = 4096;
  const std::vector<double> one =
      testing::pink_noise(2 * kOversample * period, kSamplePeriod / (2 * kOversample), 0.5, 600.0, 0.1, 31);
  std::vector<double> u_half;
  for (int p = 0; p < 10; ++p) u_half.insert(u_half.end(), one.begin(), one.end());
  auto rec = testing::simulate_actuator(truth, u_half, kSamplePeriod, kOversample);
  FrfOptions o;
  o.period_samples = period;

  // Noise-free: only the simulator's midpoint rule (relative error < (w h)^2/24 = 6e-5 at 200 Hz)
  // and the decayed transient remain; Welch with a window would show leakage far above this.
  const FrfEstimate clean = frequency::estimate_frf(rec.u, rec.x, kSamplePeriod, o);
  ASSERT_TRUE(clean.ok) << clean.reason;
  EXPECT_TRUE(clean.periodic);
  EXPECT_EQ(clean.segments, 9u);
  double worst = 0.0;
  for (std::size_t k = 0; k < clean.frf.size(); ++k) {
    const double f = clean.frf.frequency[k];
    if (f < 0.5 || f > 200.0) continue;
    const auto t = linear::valve_response(2.0 * M_PI * f, truth.valve);
    worst = std::max(worst, std::abs(clean.frf.response[k] / std::complex<double>(t.re, t.im) - 1.0));
  }
  EXPECT_LT(worst, 1e-4);
  RecordProperty("periodic_noise_free_worst_relative_error_x1e6", int(1e6 * worst));

  // With output noise: errors within the coherence bounds (n_d = 9 periods).
  testing::add_noise(rec.x, 0.002, 32);
  const FrfEstimate noisy = frequency::estimate_frf(rec.u, rec.x, kSamplePeriod, o);
  ASSERT_TRUE(noisy.ok) << noisy.reason;
  const ErrorStatistics s = compare_with_truth(noisy, truth.valve, 0.5, 600.0);
  ASSERT_GT(s.samples, 500u);
  EXPECT_LE(double(s.beyond_3), 0.02 * double(s.samples));
  EXPECT_LT(s.worst, 6.0);
}

TEST(FrfEstimate, ReferenceEstimatorRemovesInputNoiseBias) {
  // y = V x-path: use x (noisy) as the "input" of a known static gain y = 2 x + noise; H1 from the
  // noisy x is biased low by 1/(1 + N/S); P_ry/P_rx with the clean reference r = u is not.
  auto rec = simulate_valve(1 << 16, 41, 0.1, 800.0);
  std::vector<double> y(rec.x.size());
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = 2.0 * rec.x[i];
  std::vector<double> x_noisy = rec.x;
  testing::add_noise(x_noisy, 0.03, 42);
  testing::add_noise(y, 0.001, 43);
  const FrfEstimate h1 = frequency::estimate_frf(x_noisy, y, kSamplePeriod);
  const FrfEstimate hr = frequency::estimate_frf_with_reference(rec.u, x_noisy, y, kSamplePeriod);
  ASSERT_TRUE(h1.ok && hr.ok) << h1.reason << hr.reason;
  // At 150-250 Hz the noise dominates x: H1 is far below 2, the reference estimate is not.
  double h1_mean = 0.0, hr_worst = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < hr.frf.size(); ++k) {
    const double f = hr.frf.frequency[k];
    if (f < 150.0 || f > 250.0) continue;
    h1_mean += std::abs(h1.frf.response[k]);
    hr_worst = std::max(hr_worst, std::abs(hr.frf.response[k] - 2.0) / (2.0 * hr.frf.relative_sigma[k]));
    ++count;
  }
  h1_mean /= count;
  EXPECT_LT(h1_mean, 1.5);
  EXPECT_LT(hr_worst, 6.0);  // within 6σ of the combined error bound (which ignores correlation: conservative)
}

TEST(FrfEstimate, NumericalProblemsAreStatuses) {
  const std::vector<double> shortrec(50, 1.0);  // 16-sample segments give only 5 averages
  FrfEstimate e = frequency::estimate_frf(shortrec, shortrec, 1e-3);
  EXPECT_FALSE(e.ok);
  EXPECT_THAT(e.reason, ::testing::HasSubstr("too short"));

  std::vector<double> zero(4096, 0.0), y(4096, 1.0);
  e = frequency::estimate_frf(zero, y, 1e-3);
  EXPECT_FALSE(e.ok);
  EXPECT_THAT(e.reason, ::testing::HasSubstr("no power"));

  e = frequency::estimate_frf(zero, std::vector<double>(10, 0.0), 1e-3);
  EXPECT_FALSE(e.ok);
  EXPECT_THAT(e.reason, ::testing::HasSubstr("differ in length"));

  FrfOptions o;
  o.overlap = 1.0;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("overlap"));
  e = frequency::estimate_frf(y, y, 1e-3, o);
  EXPECT_FALSE(e.ok);

  o = FrfOptions{};
  o.period_samples = 1024;
  std::vector<double> wave(4096);
  for (std::size_t i = 0; i < wave.size(); ++i) wave[i] = std::sin(0.1 * double(i)) + 0.3 * std::sin(0.37 * double(i));
  e = frequency::estimate_frf(wave, wave, 1e-3, o);  // 4 periods, 1 skipped: fine
  EXPECT_TRUE(e.ok) << e.reason;
  o.period_samples = 2048;  // 2 periods, 1 skipped: too few
  e = frequency::estimate_frf(wave, wave, 1e-3, o);
  EXPECT_FALSE(e.ok);
  EXPECT_THAT(e.reason, ::testing::HasSubstr("at least 2 whole periods"));
}

TEST(FrfEstimate, LinearTrendDoesNotBiasTheEstimate) {
  // A drift on the output (e.g. a slowly creeping actuator) is removed segment by segment.
  auto rec = simulate_valve(1 << 16, 51, 0.1, 800.0);
  std::vector<double> drifting = rec.x;
  for (std::size_t i = 0; i < drifting.size(); ++i) drifting[i] += 0.5 * double(i) * kSamplePeriod;
  const FrfEstimate a = frequency::estimate_frf(rec.u, rec.x, kSamplePeriod);
  const FrfEstimate b = frequency::estimate_frf(rec.u, drifting, kSamplePeriod);
  ASSERT_TRUE(a.ok && b.ok);
  for (std::size_t k = 0; k < a.frf.size(); ++k) {
    if (a.frf.frequency[k] < 2.0 || a.frf.frequency[k] > 300.0) continue;
    // Linear detrending removes the ramp exactly; only round-off differences remain.
    EXPECT_NEAR(std::abs(a.frf.response[k] - b.frf.response[k]), 0.0, 1e-8 * std::abs(a.frf.response[k]))
        << a.frf.frequency[k];
  }
}

}  // namespace
}  // namespace hydroid
