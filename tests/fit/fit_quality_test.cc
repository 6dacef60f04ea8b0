// Fit-quality rows of signals without variance (ident/quality/fit_quality.h): a channel that only
// carries its sensor noise (a held supply pressure) is flagged and its fit % left undefined, while
// a moving channel keeps its fit %, computed here from its definition.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "ident/quality/fit_quality.h"

namespace hydroid::quality {
namespace {

TEST(FitQuality, ConstantChannelWithNoiseHasNoVariance) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 2e4);  // 0.2 bar around 200 bar
  std::vector<double> measured, predicted;
  for (int k = 0; k < 1000; ++k) {
    measured.push_back(2e7 + noise(rng));
    predicted.push_back(2e7);
  }
  QualityOptions o;
  o.noise_sigma = 2e4;
  const SignalQuality q = compute_signal_quality(measured, predicted, {}, o);
  EXPECT_TRUE(q.without_variance);
  EXPECT_TRUE(std::isnan(q.fit_percent));
  EXPECT_TRUE(std::isnan(q.r_squared));
  EXPECT_NEAR(q.rmse, 2e4, 0.1 * 2e4);  // the noise, 1000 samples: ~2 % scatter
  EXPECT_NE(format_quality_table({q}, "t").find("no variance beyond its noise"), std::string::npos);
  EXPECT_TRUE(to_json(q).value("without_variance", false));
  // Without a stated sigma only an exact constant is flagged.
  EXPECT_FALSE(compute_signal_quality(measured, predicted, {}).without_variance);
  EXPECT_TRUE(compute_signal_quality(std::vector<double>(10, 1.0), std::vector<double>(10, 1.0), {}).without_variance);
}

TEST(FitQuality, MovingChannelKeepsItsFitPercent) {
  // y = sin, prediction 0.9 sin: ||e|| / ||y - ybar|| = 0.1 exactly over whole periods.
  std::vector<double> measured, predicted;
  for (int k = 0; k < 400; ++k) {
    const double y = std::sin(2.0 * M_PI * k / 100.0);
    measured.push_back(y);
    predicted.push_back(0.9 * y);
  }
  QualityOptions o;
  o.noise_sigma = 0.01;
  const SignalQuality q = compute_signal_quality(measured, predicted, {}, o);
  EXPECT_FALSE(q.without_variance);
  EXPECT_NEAR(q.fit_percent, 90.0, 1e-9);
  // The threshold: std <= 2 sigma has no variance; the sine's std is 1/sqrt(2).
  EXPECT_TRUE(has_no_variance(1.0 / std::sqrt(2.0), 0.4));
  EXPECT_FALSE(has_no_variance(1.0 / std::sqrt(2.0), 0.3));
}

}  // namespace
}  // namespace hydroid::quality
