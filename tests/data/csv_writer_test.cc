// csv_writer: the text format, and write -> load giving bit-identical values.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "ident/core/input_error.h"
#include "ident/data/csv_writer.h"
#include "ident/data/experiment.h"
#include "tests/data/temp_files.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;

Experiment awkward_experiment() {
  Experiment e;
  std::mt19937_64 rng(20261212);  // seeded local RNG: values with all 17 significant digits
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Signal pA{"pA", "", "", {}, "Pa", 0.0};
  Signal x{"x", "", "", {}, "1", 0.0};
  Signal odd{"odd", "", "", {}, "", 0.0};
  for (int i = 0; i < 200; ++i) {
    e.time.push_back(i * 0.1);  // 0.1 steps: not exact in binary, must still round-trip
    pA.values.push_back(1e5 + 2e7 * unit(rng));
    x.values.push_back(unit(rng) * 1e-12);
    odd.values.push_back(i % 3 == 0 ? 5e-324 : (i % 3 == 1 ? 1.7976931348623157e308 : -0.0));
  }
  e.signals = {pA, x, odd};
  return e;
}

TEST(CsvWriter, FormatHasCommentsHeaderAndShortestDecimals) {
  Experiment e;
  e.time = {0.0, 0.001, 0.25};
  e.signals = {{"u", "", "", {0.1, -1.0, 1e-20}, "1", 0.0}, {"pA", "", "", {1e5, 2.5e5, 3e5}, "Pa", 0.0}};
  CsvWriteOptions options;
  options.comments = {"made by a test", "two\nlines"};
  options.signals = {"pA", "u"};
  EXPECT_EQ(format_csv(e, options),
            "# made by a test\n# two\n# lines\nt,pA,u\n0,1e+05,0.1\n0.001,250000,-1\n0.25,3e+05,1e-20\n");
  options.signals = {"pB"};
  EXPECT_THROW(format_csv(e, options), InputError);
}

TEST(CsvWriter, WriteThenLoadGivesIdenticalValues) {
  const Experiment original = awkward_experiment();
  const std::string path = (testing_data::temp_dir() / "roundtrip.csv").string();
  std::filesystem::remove(path);
  CsvWriteOptions options;
  options.comments = {"round-trip test"};
  write_csv(path, original, options);
  const Experiment loaded = load_experiment(path);
  ASSERT_EQ(loaded.time.size(), original.time.size());
  for (std::size_t i = 0; i < original.time.size(); ++i) EXPECT_EQ(loaded.time[i], original.time[i]) << i;
  ASSERT_EQ(loaded.signals.size(), 3u);
  for (std::size_t s = 0; s < 3; ++s) {
    EXPECT_EQ(loaded.signals[s].name, original.signals[s].name);
    for (std::size_t i = 0; i < original.time.size(); ++i) {
      // Bit-identical, including the sign of -0.0 and the smallest subnormal.
      EXPECT_EQ(std::signbit(loaded.signals[s].values[i]), std::signbit(original.signals[s].values[i]));
      EXPECT_EQ(loaded.signals[s].values[i], original.signals[s].values[i]) << s << " " << i;
    }
  }
}

// The size the performance note in the contract is about: 20 s at 2 kHz, time + 9 signals
// (400 010 values). No timing assert; this checks the whole-buffer parser at scale.
TEST(CsvWriter, TwentySecondsAtTwoKilohertzRoundTrips) {
  Experiment e;
  const int n = 40001;
  e.time.resize(n);
  for (int i = 0; i < n; ++i) e.time[i] = i / 2000.0;
  for (int k = 1; k <= 9; ++k) {
    Signal s{"s" + std::to_string(k), "", "", std::vector<double>(n), "", 0.0};
    for (int i = 0; i < n; ++i) s.values[i] = 1e5 * std::sin(k * e.time[i]) + k;
    e.signals.push_back(std::move(s));
  }
  const std::string path = (testing_data::temp_dir() / "large.csv").string();
  CsvWriteOptions options;
  options.force = true;
  write_csv(path, e, options);
  const Experiment loaded = load_experiment(path);
  ASSERT_EQ(loaded.size(), static_cast<std::size_t>(n));
  EXPECT_TRUE(loaded.uniform_sampling);
  EXPECT_NEAR(loaded.sample_period, 5e-4, 1e-15);
  ASSERT_EQ(loaded.signals.size(), 9u);
  EXPECT_EQ(loaded.signals[8].values, e.signals[8].values);
  EXPECT_EQ(loaded.time, e.time);
}

TEST(CsvWriter, ExistingFileNeedsForce) {
  const Experiment e = awkward_experiment();
  const std::string path = (testing_data::temp_dir() / "exists.csv").string();
  std::filesystem::remove(path);
  write_csv(path, e);
  try {
    write_csv(path, e);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("exists.csv: output file exists"));
  }
  CsvWriteOptions options;
  options.force = true;
  options.signals = {"x"};
  write_csv(path, e, options);
  EXPECT_EQ(load_experiment(path).signals.size(), 1u);
}

}  // namespace
}  // namespace hydroid
