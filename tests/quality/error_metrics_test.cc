// The error figures (ident/quality/error_metrics.h) against values worked out by hand, and the
// no-variance rule.

#include "ident/quality/error_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hydroid::quality {
namespace {

TEST(ErrorMetrics, MatchesHandComputedFigures) {
  // y = 0, 1, 2, 3 (mean 1.5, sum (y - ybar)^2 = 5, range 3); e = 0.5, -0.5, 0.5, -0.5 (sum e^2 = 1).
  const std::vector<double> y = {0.0, 1.0, 2.0, 3.0};
  const std::vector<double> e = {0.5, -0.5, 0.5, -0.5};
  const ErrorMetrics m = error_metrics(y, e, 0.25);
  EXPECT_EQ(m.samples, 4u);
  EXPECT_DOUBLE_EQ(m.rmse, 0.5);                                     // sqrt(1 / 4)
  EXPECT_DOUBLE_EQ(m.range, 3.0);
  EXPECT_DOUBLE_EQ(m.nrmse, 0.5 / 3.0);
  EXPECT_DOUBLE_EQ(m.std_dev, std::sqrt(5.0 / 4.0));
  EXPECT_DOUBLE_EQ(m.fit_percent, 100.0 * (1.0 - 1.0 / std::sqrt(5.0)));
  EXPECT_DOUBLE_EQ(m.r_squared, 1.0 - 1.0 / 5.0);
  EXPECT_DOUBLE_EQ(m.max_abs_error, 0.5);
  EXPECT_DOUBLE_EQ(m.mean_square, 4.0);                              // (0.5 / 0.25)^2
  EXPECT_FALSE(m.without_variance);                                  // std 1.118 > 2 x 0.25
}

TEST(ErrorMetrics, NoVarianceBeyondTheNoiseLeavesFitAndRSquaredOut) {
  const std::vector<double> y = {0.0, 1.0, 2.0, 3.0};
  const std::vector<double> e = {0.1, 0.1, 0.1, 0.1};
  const ErrorMetrics m = error_metrics(y, e, 0.6);  // std 1.118 <= 2 x 0.6
  EXPECT_TRUE(m.without_variance);
  EXPECT_TRUE(std::isnan(m.fit_percent));
  EXPECT_TRUE(std::isnan(m.r_squared));
  EXPECT_DOUBLE_EQ(m.rmse, 0.1);
  const ErrorMetrics constant = error_metrics({2.0, 2.0}, {0.0, 0.0});
  EXPECT_TRUE(constant.without_variance);
  EXPECT_TRUE(std::isnan(constant.nrmse));       // zero range
  EXPECT_TRUE(std::isnan(constant.mean_square)); // no sigma given
}

TEST(ErrorMetrics, EmptyGivesNoSamplesAndNoFigures) {
  const ErrorMetrics m = error_metrics({}, {});
  EXPECT_EQ(m.samples, 0u);
  EXPECT_TRUE(std::isnan(m.rmse));
  EXPECT_TRUE(std::isnan(m.fit_percent));
}

}  // namespace
}  // namespace hydroid::quality
