// The automatic Welch segment length (frf.h, SegmentChoice): the variance rule (>= 8 segments, and
// enough effective averages for a 10 % random error at the band's median coherence), the
// resolution rule (>= 5 lines in the band's first decade) and the printed bias/variance figures.
// Data: white noise through y[n] = (u[n] + u[n-1])/2 at 1 kHz, 65536 samples, with white output
// noise of a chosen level (the coherence then follows from the noise, whatever its exact value).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "ident/frequency/frf.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kSamplePeriod = 1e-3;
constexpr std::size_t kSamples = 65536;

struct Record {
  std::vector<double> u, y;
};

Record record(double output_noise) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> d(0.0, 1.0);
  Record r;
  double previous = 0.0;
  for (std::size_t i = 0; i < kSamples; ++i) {
    const double u = d(rng);
    r.u.push_back(u);
    r.y.push_back(0.5 * (u + previous) + output_noise * d(rng));
    previous = u;
  }
  return r;
}

frequency::FrfEstimate estimate(const Record& r, double lower, double upper, std::size_t segment = 0) {
  frequency::FrfOptions o;
  o.band_lower = lower;
  o.band_upper = upper;
  o.segment_length = segment;
  const frequency::FrfEstimate e = frequency::estimate_frf(r.u, r.y, kSamplePeriod, o);
  EXPECT_TRUE(e.ok) << e.reason;
  return e;
}

TEST(FrfSegmentChoice, WithoutBandTheLongestSegmentWithEightAverages) {
  // 16384 at 50 % overlap gives 7 segments, 8192 gives 15.
  const frequency::FrfEstimate e = estimate(record(0.01), 0.0, INFINITY);
  EXPECT_EQ(e.segment_length, 8192u);
  EXPECT_EQ(e.segments, 15u);
  EXPECT_TRUE(e.choice.automatic);
  EXPECT_EQ(e.choice.resolution_length, 0u);
  EXPECT_LT(e.choice.median_coherence, 0.0);  // no band: not measured
  EXPECT_THAT(e.choice.rule, StartsWith("variance: the longest power of two with >= 8 segments"));
  // df = 1/(8192 ms) = 0.1221 Hz; Hann B_e = 1.5 df; 1 % peak bias at B_r = B_e/sqrt(0.03) = 1.057 Hz.
  EXPECT_NEAR(e.choice.resolution, 1000.0 / 8192.0, 1e-12);
  EXPECT_NEAR(e.choice.bias_bandwidth, 1.5 * 1000.0 / 8192.0 / std::sqrt(0.03), 1e-12);
  const std::string text = e.choice.describe(e.segments, e.overlap, e.frf.averages);
  EXPECT_THAT(text, HasSubstr("15 segments at 50 % overlap"));
  EXPECT_THAT(text, HasSubstr("df 0.1221 Hz"));
  EXPECT_THAT(text, HasSubstr("bias < 1 % for resonances wider than 1.057 Hz"));
}

TEST(FrfSegmentChoice, HighCoherenceKeepsTheLengthAndReportsTheRandomError) {
  const frequency::FrfEstimate e = estimate(record(0.01), 1.0, 200.0);
  EXPECT_EQ(e.segment_length, 8192u);
  ASSERT_GT(e.choice.median_coherence, 0.99);
  // eps = sqrt(1 - γ²)/(|γ| sqrt(2 n_d)), Bendat & Piersol eq. (9.90), with the estimate's n_d.
  const double g2 = e.choice.median_coherence;
  EXPECT_NEAR(e.choice.random_error, std::sqrt(1.0 - g2) / std::sqrt(g2 * 2.0 * e.frf.averages), 1e-12);
  EXPECT_LT(e.choice.wanted_averages, 8.0);
  EXPECT_THAT(e.choice.describe(e.segments, e.overlap, e.frf.averages), HasSubstr("at the band's median coherence"));
}

TEST(FrfSegmentChoice, LowCoherenceTakesMoreAverages) {
  // Output noise of the signal's size: γ² around 0.5 over 1-200 Hz wants n_d ~ 50 for 10 %.
  const Record r = record(0.8);
  const frequency::FrfEstimate e = estimate(r, 1.0, 200.0);
  const double g2 = e.choice.pilot_coherence;  // the rule reads the pilot (8-segment) estimate
  ASSERT_GT(g2, 0.3);
  ASSERT_LT(g2, 0.7);
  EXPECT_NEAR(e.choice.wanted_averages, (1.0 - g2) / (2.0 * g2 * 0.01), 1e-9);
  EXPECT_THAT(e.choice.rule, StartsWith("variance: median coherence"));
  EXPECT_LT(e.segment_length, 8192u);
  // The longest power of two that gives the wanted averages: this one does, twice as long does not.
  EXPECT_GE(e.frf.averages, e.choice.wanted_averages);
  const frequency::FrfEstimate longer = estimate(r, 1.0, 200.0, 2 * e.segment_length);
  EXPECT_LT(longer.frf.averages, e.choice.wanted_averages);
  // The chosen n_d brings the random error at the median coherence to 10 % or below.
  EXPECT_LE(e.choice.random_error, 0.1 + 1e-9);
}

TEST(FrfSegmentChoice, ResolutionAtTheBandsLowEdgeWins) {
  // f_low = 0.05 Hz: >= 5 lines in 0.05-0.5 Hz needs df <= 0.09 Hz, L >= 11111: 16384 (7 segments).
  const Record r = record(0.01);
  frequency::FrfEstimate e = estimate(r, 0.05, 200.0);
  EXPECT_EQ(e.segment_length, 16384u);
  EXPECT_EQ(e.choice.resolution_length, 16384u);
  EXPECT_EQ(e.choice.variance_length, 8192u);
  EXPECT_THAT(e.choice.rule, StartsWith("resolution: >= 5 lines in 0.05 .. 0.5 Hz"));
  EXPECT_THAT(e.choice.rule, HasSubstr("(the variance rule alone gives 8192)"));
  // f_low = 0.01 Hz wants 65536 samples, one segment: the record's longest 2-segment length instead.
  e = estimate(r, 0.01, 200.0);
  EXPECT_EQ(e.choice.resolution_length, 65536u);
  EXPECT_EQ(e.segment_length, 32768u);
  EXPECT_EQ(e.segments, 3u);
  EXPECT_THAT(e.choice.rule, HasSubstr("the record holds 2 segments of 32768 only"));
}

TEST(FrfSegmentChoice, AnExplicitSegmentWins) {
  const frequency::FrfEstimate e = estimate(record(0.8), 0.01, 200.0, 1024);
  EXPECT_EQ(e.segment_length, 1024u);
  EXPECT_FALSE(e.choice.automatic);
  EXPECT_EQ(e.choice.rule, "given");
  EXPECT_NEAR(e.choice.resolution, 1000.0 / 1024.0, 1e-12);
}

}  // namespace
}  // namespace hydroid
