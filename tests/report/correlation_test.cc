// Residual whiteness statistics used by the report's correlation plots.
#include "ident/report/correlation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ident/core/input_error.h"
#include "ident/report/report_builder.h"

namespace hydroid {
namespace {

std::vector<double> white(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(n);
  for (double& v : x) v = g(rng);
  return x;
}

TEST(Correlation, WhiteNoiseStaysInsideTheNinetyNinePercentBand) {
  const std::size_t n = 20000;
  const std::vector<double> e = white(n, 1);
  const std::vector<double> r = normalised_autocorrelation(e, 25);
  ASSERT_EQ(r.size(), 26u);
  EXPECT_DOUBLE_EQ(r[0], 1.0);
  const double band = 2.576 / std::sqrt(static_cast<double>(n));
  int outside = 0;
  for (int k = 1; k <= 25; ++k) outside += std::fabs(r[static_cast<std::size_t>(k)]) > band;
  // For white noise, P(more than 2 of 25 lags outside a 99 % band) = 0.2 % (binomial, p = 0.01).
  EXPECT_LE(outside, 2);
}

TEST(Correlation, AutoregressiveResidualShowsItsPole) {
  // e_t = a e_{t-1} + w_t has r(k) = a^k; N = 1e5 gives a standard error of r(k) below 0.01.
  const double a = 0.8;
  std::vector<double> w = white(100000, 2), e(w.size());
  e[0] = w[0];
  for (std::size_t t = 1; t < e.size(); ++t) e[t] = a * e[t - 1] + w[t];
  const std::vector<double> r = normalised_autocorrelation(e, 5);
  for (int k = 1; k <= 5; ++k) EXPECT_NEAR(r[static_cast<std::size_t>(k)], std::pow(a, k), 0.03) << "k=" << k;
}

TEST(Correlation, CrossCorrelationPeaksAtTheDelayWithPositiveLagForResidualAfterInput) {
  const std::vector<double> u = white(5000, 3);
  std::vector<double> e(u.size(), 0.0);
  for (std::size_t t = 3; t < e.size(); ++t) e[t] = -2.0 * u[t - 3];  // residual follows the input by 3
  const std::vector<double> r = normalised_cross_correlation(e, u, 25);
  ASSERT_EQ(r.size(), 51u);
  EXPECT_NEAR(r[25 + 3], -1.0, 1e-3);  // sum over N-3 of N samples and normalised by the full sums
  EXPECT_LT(std::fabs(r[25 - 3]), 0.06);
  EXPECT_LT(std::fabs(r[25]), 0.06);
}

TEST(Correlation, ConstantSignalsGiveZeros) {
  const std::vector<double> c(100, 3.0), u = white(100, 4);
  for (double v : normalised_autocorrelation(c, 10)) EXPECT_EQ(v, 0.0);
  for (double v : normalised_cross_correlation(c, u, 10)) EXPECT_EQ(v, 0.0);
  for (double v : normalised_cross_correlation(u, c, 10)) EXPECT_EQ(v, 0.0);
}

TEST(ReportBuilder, AddComparisonAddsAutoAndCrossCorrelationsWithBand) {
  TimeSeriesComparison c;
  c.experiment = "step";
  c.signal = "y";
  c.unit = "m";
  const std::size_t n = 4000;
  c.t.resize(n);
  c.measured = white(n, 5);
  c.simulated.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) c.t[i] = 1e-3 * static_cast<double>(i);
  ReportData report;
  add_comparison(report, c, {{"u", white(n, 6)}, {"pS", white(n, 7)}});
  ASSERT_EQ(report.time_series.size(), 1u);
  ASSERT_EQ(report.correlations.size(), 3u);
  EXPECT_TRUE(report.correlations[0].input.empty());
  EXPECT_EQ(report.correlations[0].lags.front(), 0);
  EXPECT_EQ(report.correlations[0].lags.back(), 25);
  EXPECT_EQ(report.correlations[1].input, "u");
  EXPECT_EQ(report.correlations[1].lags.front(), -25);
  EXPECT_EQ(report.correlations[1].values.size(), 51u);
  EXPECT_NEAR(correlation_band(report.correlations[2]), 2.576 / std::sqrt(4000.0), 1e-12);
  EXPECT_NEAR(report.correlations[0].sample_period, 1e-3, 1e-12);
  EXPECT_THROW(add_residual_correlations(report, "step", "y", c.measured, {{"u", {1.0, 2.0}}}, 1e-3), InputError);
}

}  // namespace
}  // namespace hydroid
