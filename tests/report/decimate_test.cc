// Min/max decimation for plotting: nothing a reader must see (a spike) may disappear.
#include "ident/report/decimate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace hydroid {
namespace {

TEST(DecimateMinMax, SingleSampleSpikeSurvivesOneMillionSamplesIntoTwoThousandBuckets) {
  const std::size_t n = 1000000, spike_up = 123457, spike_down = 876543;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::vector<double> t(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = 1e-4 * static_cast<double>(i);
    y[i] = std::sin(2.0 * 3.14159265358979 * 0.5 * t[i]) + noise(rng);
  }
  y[spike_up] = 25.0;
  y[spike_down] = -30.0;
  const DecimatedSeries d = decimate_min_max(t, y, 2000);
  ASSERT_EQ(d.t.size(), d.y.size());
  EXPECT_LE(d.t.size(), 4000u);
  EXPECT_GE(d.t.size(), 3990u);  // noise: min and max of a 500-sample bucket are almost never the same sample
  // The spikes are kept exactly, at their own time.
  const auto up = std::find(d.y.begin(), d.y.end(), 25.0);
  ASSERT_NE(up, d.y.end());
  EXPECT_EQ(d.t[static_cast<std::size_t>(up - d.y.begin())], t[spike_up]);
  const auto down = std::find(d.y.begin(), d.y.end(), -30.0);
  ASSERT_NE(down, d.y.end());
  EXPECT_EQ(d.t[static_cast<std::size_t>(down - d.y.begin())], t[spike_down]);
  // Global extremes of the decimated curve are those of the record; time stays increasing.
  EXPECT_EQ(*std::max_element(d.y.begin(), d.y.end()), 25.0);
  EXPECT_EQ(*std::min_element(d.y.begin(), d.y.end()), -30.0);
  EXPECT_TRUE(std::is_sorted(d.t.begin(), d.t.end()));
  EXPECT_LT(d.t.front(), t[n / 2000]);  // the first point lies in the first bucket
}

TEST(DecimateMinMax, EveryBucketKeepsItsExtremes) {
  // 10 buckets of 10 samples; in bucket b the max is at offset b % 10 and the min at 9 - b % 10.
  std::vector<double> t(100), y(100, 0.0);
  for (std::size_t i = 0; i < 100; ++i) t[i] = static_cast<double>(i);
  for (std::size_t b = 0; b < 10; ++b) {
    y[10 * b + b] = 1.0 + static_cast<double>(b);
    if (9 - b != b) y[10 * b + 9 - b] = -1.0 - static_cast<double>(b);
  }
  const DecimatedSeries d = decimate_min_max(t, y, 10);
  ASSERT_EQ(d.t.size(), 20u);
  for (std::size_t b = 0; b < 10; ++b) {
    const double lo = std::min(static_cast<double>(10 * b + b), static_cast<double>(10 * b + 9 - b));
    EXPECT_EQ(d.t[2 * b], lo) << "bucket " << b;
    EXPECT_EQ(*std::max_element(d.y.begin() + 2 * b, d.y.begin() + 2 * b + 2), 1.0 + static_cast<double>(b));
  }
}

TEST(DecimateMinMax, ShortRecordsAndGaps) {
  const std::vector<double> t{0, 1, 2, 3}, y{1, 2, 3, 4};
  const DecimatedSeries same = decimate_min_max(t, y, 2);
  EXPECT_EQ(same.y, y);
  EXPECT_EQ(same.t, t);
  // A bucket without finite values becomes one NaN (a gap in the line), not a fake value.
  std::vector<double> tt(40), yy(40, 1.0);
  for (std::size_t i = 0; i < 40; ++i) tt[i] = static_cast<double>(i);
  for (std::size_t i = 10; i < 20; ++i) yy[i] = std::nan("");
  const DecimatedSeries gap = decimate_min_max(tt, yy, 4);
  ASSERT_EQ(gap.y.size(), 4u);  // constant buckets: min and max are the same (first) sample
  EXPECT_TRUE(std::isnan(gap.y[1]));
  EXPECT_EQ(gap.t[1], 10.0);
}

TEST(ThinScatter, KeepsStrideAndExtremes) {
  std::vector<double> y(100000, 0.0);
  y[12345] = 9.0;
  y[54321] = -9.0;
  const std::vector<std::size_t> kept = thin_scatter(y, 1000);
  EXPECT_LE(kept.size(), 1002u);
  EXPECT_GE(kept.size(), 1000u);
  EXPECT_TRUE(std::binary_search(kept.begin(), kept.end(), 12345u));
  EXPECT_TRUE(std::binary_search(kept.begin(), kept.end(), 54321u));
  EXPECT_EQ(thin_scatter(std::vector<double>(10, 1.0), 1000).size(), 10u);
}

}  // namespace
}  // namespace hydroid
