// The report's residual-correlation plots, built from plain vectors (ident/report/report_builder.h)
// with the whiteness statistics of ident/quality/: lags and values must line up and the band follow N.
#include "ident/report/report_builder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ident/core/input_error.h"

namespace hydroid {
namespace {

std::vector<double> white(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(n);
  for (double& v : x) v = g(rng);
  return x;
}

// Value of `plot` at lag k (fails the test if the lag is missing).
double at_lag(const CorrelationPlot& plot, int k) {
  for (std::size_t i = 0; i < plot.lags.size(); ++i) {
    if (plot.lags[i] == k) return plot.values.at(i);
  }
  ADD_FAILURE() << "lag " << k << " missing";
  return std::nan("");
}

TEST(ReportBuilder, WhiteResidualStaysInsideTheNinetyNinePercentBand) {
  const std::size_t n = 20000;
  ReportData report;
  add_residual_correlations(report, "run", "y", white(n, 1), {}, 1e-3);
  ASSERT_EQ(report.correlations.size(), 1u);
  const CorrelationPlot& r = report.correlations[0];
  EXPECT_DOUBLE_EQ(at_lag(r, 0), 1.0);
  EXPECT_NEAR(correlation_band(r), 2.576 / std::sqrt(20000.0), 1e-15);
  int outside = 0;
  for (int k = 1; k <= 25; ++k) outside += std::fabs(at_lag(r, k)) > correlation_band(r);
  // For white noise, P(more than 2 of 25 lags outside a 99 % band) = 0.2 % (binomial, p = 0.01).
  EXPECT_LE(outside, 2);
}

TEST(ReportBuilder, AutoregressiveResidualShowsItsPoleAtTheRightLags) {
  // e_t = a e_{t-1} + w_t has r(k) = a^k; with N = 1e5 the standard error of r(k) is below 0.01.
  const double a = 0.8;
  const std::vector<double> w = white(100000, 2);
  std::vector<double> e(w.size());
  e[0] = w[0];
  for (std::size_t t = 1; t < e.size(); ++t) e[t] = a * e[t - 1] + w[t];
  ReportData report;
  add_residual_correlations(report, "run", "y", e, {}, 1e-3, 5);
  for (int k = 1; k <= 5; ++k) EXPECT_NEAR(at_lag(report.correlations[0], k), std::pow(a, k), 0.03) << "k=" << k;
}

TEST(ReportBuilder, CrossCorrelationPeaksAtPositiveLagWhenTheResidualFollowsTheInput) {
  const std::vector<double> u = white(5000, 3);
  std::vector<double> e(u.size(), 0.0);
  for (std::size_t t = 3; t < e.size(); ++t) e[t] = -2.0 * u[t - 3];  // residual 3 samples after input
  ReportData report;
  add_residual_correlations(report, "run", "y", e, {{"u", u}}, 1e-3);
  ASSERT_EQ(report.correlations.size(), 2u);
  const CorrelationPlot& cross = report.correlations[1];
  EXPECT_EQ(cross.input, "u");
  ASSERT_EQ(cross.lags.size(), 51u);
  EXPECT_EQ(cross.lags.front(), -25);
  EXPECT_NEAR(at_lag(cross, 3), -1.0, 1e-3);  // sums over N-3 of N samples: |r| = 1 - O(3/N)
  // Elsewhere white: within 4 standard errors 1/sqrt(N) = 0.014.
  EXPECT_LT(std::fabs(at_lag(cross, -3)), 0.06);
  EXPECT_LT(std::fabs(at_lag(cross, 0)), 0.06);
}

TEST(ReportBuilder, NonFiniteSamplesAndConstantResidualsGiveFiniteValues) {
  std::vector<double> e = white(1000, 4);
  e[10] = std::nan("");
  ReportData report;
  add_residual_correlations(report, "run", "y", e, {{"u", white(1000, 5)}}, 1e-3);
  for (const CorrelationPlot& p : report.correlations) {
    for (double v : p.values) EXPECT_TRUE(std::isfinite(v));
  }
  ReportData constant;
  add_residual_correlations(constant, "run", "y", std::vector<double>(100, 2.0), {}, 1e-3);
  for (double v : constant.correlations[0].values) EXPECT_EQ(v, 0.0);
}

TEST(ReportBuilder, AddComparisonAddsTheSeriesAndItsCorrelations) {
  TimeSeriesComparison c;
  c.experiment = "step";
  c.signal = "y";
  c.unit = "m";
  const std::size_t n = 4000;
  c.t.resize(n);
  c.measured = white(n, 5);
  c.simulated.assign(n, 0.5);
  for (std::size_t i = 0; i < n; ++i) c.t[i] = 1e-3 * static_cast<double>(i);
  ReportData report;
  add_comparison(report, c, {{"u", white(n, 6)}, {"pS", white(n, 7)}});
  ASSERT_EQ(report.time_series.size(), 1u);
  ASSERT_EQ(report.correlations.size(), 3u);
  EXPECT_TRUE(report.correlations[0].input.empty());
  EXPECT_EQ(report.correlations[0].lags.back(), 25);
  EXPECT_EQ(report.correlations[2].input, "pS");
  EXPECT_EQ(report.correlations[2].values.size(), 51u);
  EXPECT_NEAR(report.correlations[0].sample_period, 1e-3, 1e-12);
  EXPECT_EQ(residual_of(c)[7], c.measured[7] - 0.5);
  EXPECT_THROW(add_residual_correlations(report, "step", "y", c.measured, {{"u", {1.0, 2.0}}}, 1e-3), InputError);
  EXPECT_THROW(add_residual_correlations(report, "step", "y", c.measured, {}, 1e-3, -1), InputError);
}

}  // namespace
}  // namespace hydroid
