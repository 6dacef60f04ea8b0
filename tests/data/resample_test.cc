// "resample": a jittered acquisition clock put on a uniform grid, held signals taking the held value,
// and a clock beyond the tolerance refused with the line of the worst step.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "ident/core/input_error.h"
#include "ident/data/experiment.h"
#include "ident/data/resample.h"
#include "tests/data/temp_files.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;
using testing_data::write_temp;

constexpr double pi = 3.14159265358979323846;
constexpr double h = 1e-3;
constexpr double w = 2 * pi * 5.0;  // y = 0.05 sin(2 pi 5 t) m

/// 1 kHz clock with every sample time moved by up to +-0.5 % of the step (steps vary by up to 1 %),
/// y evaluated exactly at the jittered times, u a command switching every 100 samples.
std::string jittered_csv(std::size_t samples, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> jitter(-0.005 * h, 0.005 * h);
  std::string text = "t,y,u\n";
  char line[120];
  for (std::size_t i = 0; i < samples; ++i) {
    const double t = static_cast<double>(i) * h + (i == 0 ? 0.0 : jitter(random));
    std::snprintf(line, sizeof line, "%.17g,%.17g,%d\n", t, 0.05 * std::sin(w * t), static_cast<int>((i / 100) % 2));
    text += line;
  }
  return text;
}

TEST(Resample, JitteredKilohertzClockIsResampledAndDifferentiated) {
  write_temp("jitter.json", R"({"resample": {"tolerance": 0.05},
    "derive": [{"name": "v", "derivative": {"of": "y", "order": 1},
                "filter": {"type": "butterworth", "order": 4, "cutoff": 30.0}}]})");
  const std::string path = write_temp("jitter.csv", jittered_csv(3000, 11));
  // Without "resample" the clock is not uniform (steps differ by up to 1 % > 1e-6).
  EXPECT_FALSE(load_experiment(write_temp("jitter_plain.csv", jittered_csv(3000, 11))).uniform_sampling);

  const Experiment e = load_experiment(path);
  EXPECT_TRUE(e.uniform_sampling);
  ASSERT_EQ(e.processing.size(), 2u);
  EXPECT_THAT(e.processing[0].description, HasSubstr("resampled 3000 samples"));
  // The median of 2999 steps jittered by at most 1 % is within 1 % of 1 ms.
  EXPECT_NEAR(e.sample_period, h, 0.01 * h);
  for (std::size_t i = 1; i < e.size(); ++i) ASSERT_NEAR(e.time[i] - e.time[i - 1], e.sample_period, 1e-12);

  // y interpolated linearly between samples at most 1.01 ms apart: error <= step^2 / 8 |y''|
  // = (1.01e-3)^2 / 8 * 0.05 w^2 = 6.3e-6 m.
  const Signal& y = *e.find("y");
  const Signal& v = *e.find("v");
  double worst_y = 0.0, worst_v = 0.0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    worst_y = std::max(worst_y, std::abs(y.values[i] - 0.05 * std::sin(w * e.time[i])));
    worst_v = std::max(worst_v, std::abs(v.values[i] - 0.05 * w * std::cos(w * e.time[i])));
  }
  EXPECT_LT(worst_y, 6.4e-6);
  // v: the interpolation error is a smooth, mostly low-frequency ripple of the same size; its
  // derivative is bounded by the step-to-step change of the error over h, (2 * 6.3e-6 m) / 1 ms =
  // 0.013 m/s on an amplitude 1.57 m/s, and the 30 Hz filter removes the jitter-rate part.
  EXPECT_LT(worst_v, 0.013);
  EXPECT_LT(worst_v / (0.05 * w), 0.01);

  // The held command keeps its two values (no interpolated 0.5).
  for (const double value : e.find("u")->values) ASSERT_TRUE(value == 0.0 || value == 1.0);
}

TEST(Resample, HeldSignalTakesTheValueHeldAtTheGridTime) {
  // Samples at 0, 1.02, 1.98, 3.0 ms: steps 1.02, 0.96, 1.02 ms, median 1.02 ms (0.96 is 5.9 % off,
  // inside the 10 % tolerance); the grid is 0, 1.02, 2.04 ms.
  write_temp("held.json", R"({"resample": {"tolerance": 0.1}, "hold": {"cmd": "zero_order"}})");
  const Experiment e = load_experiment(write_temp("held.csv", "t,cmd,p\n0,0,0\n0.00102,1,1.02\n0.00198,2,1.98\n0.003,3,3\n"));
  ASSERT_EQ(e.size(), 3u);
  EXPECT_NEAR(e.time[2], 2.04e-3, 1e-15);
  const Signal& cmd = *e.find("cmd");
  EXPECT_EQ(cmd.hold, InputHold::zero_order);
  EXPECT_EQ(cmd.values[1], 1.0);  // grid 1.02 ms is a sample
  EXPECT_EQ(cmd.values[2], 2.0);  // grid 2.04 ms: the value held since 1.98 ms
  EXPECT_NEAR(e.find("p")->values[2], 2.04, 1e-9);  // linear: interpolated
}

TEST(Resample, JitterBeyondTheToleranceIsRefusedWithTheLine) {
  // Header on line 2, the step 0.003 -> 0.0045 s (50 % long) ends on line 7.
  write_temp("gap.json", "{\n  \"resample\": {\"tolerance\": 0.02}}");
  const std::string path = write_temp("gap.csv", "# clock hiccup\nt,y\n0,0\n0.001,1\n0.002,2\n0.003,3\n0.0045,4\n0.0055,5\n0.0065,6\n");
  try {
    load_experiment(path);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_THAT(message, HasSubstr(path + ":7:"));
    EXPECT_THAT(message, HasSubstr("from t = 0.003 s to t = 0.0045 s (line 7)"));
    EXPECT_THAT(message, HasSubstr("50 % off the median step 0.001 s"));
    EXPECT_THAT(message, HasSubstr("accepts at most 2 %"));
    EXPECT_THAT(message, HasSubstr("gap.json:2:"));
  }
}

TEST(Resample, MedianStepOfEvenAndOddCounts) {
  EXPECT_DOUBLE_EQ(median_step({0.0, 1.0, 3.0, 4.0}), 1.0);       // steps 1, 2, 1
  EXPECT_DOUBLE_EQ(median_step({0.0, 1.0, 3.0, 6.0, 10.0}), 2.5);  // steps 1, 2, 3, 4
}

}  // namespace
}  // namespace hydroid
