// Trend of a parameter over a rig's items: the weighted straight line against closed forms.
#include "ident/batch/parameter_trend.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hydroid::batch {
namespace {

TEST(DaysFromDate, KnownDaysAndInvalidDates) {
  long d = 0;
  ASSERT_TRUE(days_from_date("1970-01-01", &d));
  EXPECT_EQ(d, 0);
  ASSERT_TRUE(days_from_date("2000-03-01", &d));
  EXPECT_EQ(d, 11017);  // 30 years incl. 7 leap days (72..96) = 10957, + Jan 31 + Feb 29 (2000 is leap)
  ASSERT_TRUE(days_from_date("2026-12-08", &d));
  long first = 0;
  ASSERT_TRUE(days_from_date("2026-12-01", &first));
  EXPECT_EQ(d - first, 7);
  EXPECT_FALSE(days_from_date("2026-02-29", &d));
  EXPECT_FALSE(days_from_date("2026-13-01", &d));
  EXPECT_FALSE(days_from_date("day 3", &d));
  EXPECT_FALSE(days_from_date("2026-12-01x", &d));
}

std::vector<TrendPoint> points(const std::vector<double>& values, double se) {
  std::vector<TrendPoint> p;
  for (std::size_t i = 0; i < values.size(); ++i)
    p.push_back({"item" + std::to_string(i), "2026-12-0" + std::to_string(i + 1), values[i], se});
  return p;
}

TEST(FitTrend, EqualWeightsGiveTheOrdinarySlopeAndItsStandardError) {
  // x = 0..4 (days), values with residuals +-0.1 about 1 + 0.5 x; s = 0.1: s_b = s / sqrt(Sxx), Sxx = 10.
  const std::vector<double> v = {1.1, 1.4, 2.1, 2.4, 3.0};
  const ParameterTrend t = fit_trend("p", "A", "m", points(v, 0.1), 3.0);
  EXPECT_EQ(t.x_label, "days since 2026-12-01");
  EXPECT_EQ(t.x_unit, "day");
  // b = sum (x - 2)(y - ybar) / 10 with ybar = 2: (-2)(-0.9) + (-1)(-0.6) + 0 + (1)(0.4) + 2(1.0) = 4.8
  EXPECT_NEAR(t.slope, 0.48, 1e-12);
  EXPECT_NEAR(t.intercept, 2.0 - 0.48 * 2.0, 1e-12);
  EXPECT_NEAR(t.change, 0.48 * 4.0, 1e-12);
  // Residuals 0.14, -0.04, 0.18, 0.0, 0.12 - ... : chi^2 / 3 against 1 decides the Birge ratio.
  double chi2 = 0;
  for (int i = 0; i < 5; ++i) {
    const double r = v[i] - t.intercept - t.slope * i;
    chi2 += r * r / 0.01;
  }
  const double birge = std::max(1.0, std::sqrt(chi2 / 3.0));
  EXPECT_NEAR(t.birge_ratio, birge, 1e-12);
  EXPECT_NEAR(t.slope_standard_error, 0.1 / std::sqrt(10.0) * birge, 1e-12);
  EXPECT_TRUE(t.drifting);  // 0.48 against ~0.03
}

TEST(FitTrend, ScatterWithinTheStandardErrorsIsSteady) {
  const ParameterTrend t = fit_trend("p", "A", "m", points({1.0, 1.1, 0.9, 1.05, 0.95, 1.0}, 0.1), 3.0);
  EXPECT_DOUBLE_EQ(t.birge_ratio, 1.0);
  EXPECT_NEAR(t.slope_standard_error, 0.1 / std::sqrt(17.5), 1e-12);  // Sxx of 0..5 = 17.5
  EXPECT_FALSE(t.drifting);
}

TEST(FitTrend, WeightsFollowTheStandardErrors) {
  // Two precise points on y = x and one imprecise far off: the line follows the precise ones.
  std::vector<TrendPoint> p = {{"a", "2026-12-01", 0.0, 0.001}, {"b", "2026-12-02", 1.0, 0.001},
                               {"c", "2026-12-03", 10.0, 1000.0}};
  const ParameterTrend t = fit_trend("p", "A", "m", p, 3.0);
  EXPECT_TRUE(t.weighted);
  EXPECT_NEAR(t.slope, 1.0, 1e-4);
}

TEST(FitTrend, UndatedItemsUseTheirOrderAndFewPointsGiveNoDrift) {
  std::vector<TrendPoint> p = {{"b", "later", 2.0, 0.1}, {"a", "early", 1.0, 0.1}};
  const ParameterTrend t = fit_trend("p", "A", "m", p, 3.0);
  EXPECT_EQ(t.x_label, "item (date order)");
  EXPECT_EQ(t.x_unit, "item");
  EXPECT_EQ(t.points[0].item, "a");  // "early" < "later"
  EXPECT_NEAR(t.slope, 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(t.slope_standard_error));
  EXPECT_FALSE(t.drifting);
}

TEST(FitTrend, WithoutStandardErrorsTheScatterIsTheError) {
  std::vector<TrendPoint> p = points({1.0, 2.0, 2.5, 4.0}, std::nan(""));
  const ParameterTrend t = fit_trend("p", "A", "m", p, 3.0);
  EXPECT_FALSE(t.weighted);
  // OLS: Sxx = 5, b = [(-1.5)(-1.375) + (-0.5)(-0.375) + 0.5(0.125) + 1.5(1.625)] / 5 = 0.95
  EXPECT_NEAR(t.slope, 0.95, 1e-12);
  double ss = 0;
  for (int i = 0; i < 4; ++i) {
    const double r = p[i].value - t.intercept - t.slope * i;
    ss += r * r;
  }
  EXPECT_NEAR(t.slope_standard_error, std::sqrt(ss / 2.0 / 5.0), 1e-12);
}

}  // namespace
}  // namespace hydroid::batch
