// hydroid inspect: the summary's statistics and findings on a hand-made fixture
// (tests/data/fixtures/inspect_fixture.csv), the command's text and JSON output, and exit code 2
// with file:line:column on bad input.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "ident/data/experiment.h"
#include "ident/data/summary.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;

const std::string fixture = std::string(HYDROID_SOURCE_DIR) + "/tests/data/fixtures/inspect_fixture.csv";

// Worked out by hand from the fixture:
//   u = 0, .5, 1, 1, 1, .5, 0, -.5, -1, -.5: mean 0.2; deviations^2 sum 4.6 -> std sqrt(0.46)
//   p = 10..100 bar step 10: mean 55 bar, population std 10 sqrt(8.25) bar
//   y = 0..9 mm: mean 4.5 mm, std sqrt(8.25) mm
//   steps: eight of 1 ms, one of 2 ms (after t = 5 ms): median 1 ms, one gap; mean step 10/9 ms
// Tolerances: 1e-12 relative covers summation rounding of ten terms of decimal inputs.
TEST(Summary, StatisticsAndFindingsOfTheFixture) {
  const ExperimentSummary s = summarize(load_experiment(fixture));
  EXPECT_EQ(s.samples, 10u);
  EXPECT_NEAR(s.duration, 0.010, 1e-15);
  EXPECT_FALSE(s.uniform);
  EXPECT_NEAR(s.median_step, 0.001, 1e-15);
  EXPECT_NEAR(s.min_step, 0.001, 1e-15);
  EXPECT_NEAR(s.max_step, 0.002, 1e-15);
  EXPECT_NEAR(s.sample_rate, 900.0, 1e-9);
  ASSERT_EQ(s.gaps.size(), 1u);
  EXPECT_EQ(s.gaps[0].index, 6u);
  EXPECT_NEAR(s.gaps[0].t_before, 0.005, 1e-15);
  EXPECT_NEAR(s.gaps[0].step, 0.002, 1e-15);

  ASSERT_EQ(s.signals.size(), 4u);
  const SignalSummary& u = s.signals[0];
  EXPECT_EQ(u.name, "u");
  EXPECT_EQ(u.min, -1.0);
  EXPECT_EQ(u.max, 1.0);
  EXPECT_NEAR(u.mean, 0.2, 1e-12);
  EXPECT_NEAR(u.std, std::sqrt(0.46), 1e-12);
  ASSERT_EQ(u.clipping.size(), 1u);  // the single -1 sample is not a run of 3
  EXPECT_TRUE(u.clipping[0].at_max);
  EXPECT_EQ(u.clipping[0].samples, 3u);
  EXPECT_EQ(u.clipping[0].runs, 1u);
  EXPECT_NEAR(u.clipping[0].fraction, 0.3, 1e-15);
  EXPECT_NEAR(u.clipping[0].first_time, 0.002, 1e-15);
  EXPECT_FALSE(u.constant);

  const SignalSummary& p = s.signals[1];
  EXPECT_EQ(p.name, "pA");
  EXPECT_EQ(p.source_column, "p_bar");
  EXPECT_EQ(p.file_unit, "bar");
  EXPECT_EQ(p.si_unit, "Pa");
  EXPECT_EQ(p.min, 1e6);
  EXPECT_EQ(p.max, 1e7);
  EXPECT_NEAR(p.mean, 5.5e6, 1e-12 * 5.5e6);
  EXPECT_NEAR(p.std, 1e6 * std::sqrt(8.25), 1e-12 * 3e6);
  EXPECT_TRUE(p.clipping.empty());

  const SignalSummary& y = s.signals[2];
  EXPECT_NEAR(y.mean, 4.5e-3, 1e-15);
  EXPECT_NEAR(y.std, 1e-3 * std::sqrt(8.25), 1e-15);

  const SignalSummary& c = s.signals[3];
  EXPECT_TRUE(c.constant);
  EXPECT_EQ(c.std, 0.0);
  EXPECT_TRUE(c.clipping.empty());  // a constant signal is reported as constant, not clipped
}

TEST(Summary, ClippingNeedsHalfAPercentOfSamples) {
  // 1000 samples of a ramp with one run of 4 at the maximum: 0.4 % < 0.5 % -> not clipping;
  // a run of 5 is 0.5 % -> clipping.
  for (const int run : {4, 5}) {
    Experiment e;
    Signal sig{"u", "u", "", {}, "1", 0.0};
    for (int i = 0; i < 1000; ++i) {
      e.time.push_back(i * 1e-3);
      sig.values.push_back(i >= 1000 - run ? 1.0 : i * 1e-4);
    }
    e.signals = {sig};
    const ExperimentSummary s = summarize(e);
    EXPECT_EQ(s.signals[0].clipping.size(), run == 5 ? 1u : 0u) << run;
  }
}

TEST(Summary, NormalisedSignalsOutsideTheirRangeAreFlagged) {
  Experiment e;
  e.time = {0.0, 1.0, 2.0};
  e.signals = {{"x", "spool", "", {-0.5, 1.2, 0.0}, "1", 0.0}, {"u", "u", "", {-1.0, 1.0, 0.0}, "1", 0.0},
               {"pA", "pA", "", {-5.0, 5.0, 0.0}, "Pa", 0.0}};
  const ExperimentSummary s = summarize(e);
  EXPECT_TRUE(s.signals[0].outside_range);   // 1.2 > 1
  EXPECT_FALSE(s.signals[1].outside_range);  // exactly at the bounds is inside
  EXPECT_FALSE(s.signals[2].outside_range);  // pressures have no contract range
}

struct CommandRun {
  int exit_code;
  std::string output;
};

CommandRun run_hydroid(const std::string& arguments) {
  const std::string command = std::string(HYDROID_BINARY) + " " + arguments;
  FILE* pipe = popen(command.c_str(), "r");
  CommandRun result{-1, ""};
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

TEST(InspectCommand, TextOutputShowsSamplingSignalsAndFindings) {
  const CommandRun r = run_hydroid("inspect " + fixture + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("description: inspect test fixture (hand-made, not a measurement)"));
  EXPECT_THAT(r.output, HasSubstr("rig:         none"));
  EXPECT_THAT(r.output, HasSubstr("samples:     10"));
  EXPECT_THAT(r.output, HasSubstr("duration:    0.01 s (t = 0 .. 0.01 s)"));
  EXPECT_THAT(r.output, HasSubstr("sample rate: 900 Hz (mean; NOT uniform: step min 0.001 s, median 0.001 s, max 0.002 s)"));
  EXPECT_THAT(r.output, HasSubstr("pA    p_bar   bar -> Pa  1e+06         1e+07         5.5e+06       2.87228e+06"));
  EXPECT_THAT(r.output, HasSubstr("y     y       mm -> m    0             0.009         0.0045        0.00287228"));
  EXPECT_THAT(r.output, HasSubstr("gaps:      1 step(s) > 1.5 x median step 0.001 s: 0.002 s after t = 0.005 s"));
  EXPECT_THAT(r.output, HasSubstr("clipping:  u sits at its max 1 in 1 run(s) of >= 3 samples, 3 samples (30 %), first at t = 0.002 s"));
  EXPECT_THAT(r.output, HasSubstr("constant:  c = 5"));
  EXPECT_THAT(r.output, HasSubstr("range:     ok"));
}

TEST(InspectCommand, JsonOutputCarriesTheSameValues) {
  const CommandRun r = run_hydroid("inspect --json " + fixture + " 2>/dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["samples"], 10);
  EXPECT_EQ(j["uniform"], false);
  EXPECT_EQ(j["gaps"].size(), 1u);
  EXPECT_EQ(j["signals"][1]["name"], "pA");
  EXPECT_NEAR(j["signals"][1]["mean"].get<double>(), 5.5e6, 1e-6);
  EXPECT_EQ(j["signals"][0]["clipping"][0]["samples"], 3);
  EXPECT_EQ(j["sha256"].get<std::string>().size(), 64u);
}

TEST(InspectCommand, MapAndUnitFlagsOverrideTheSidecar) {
  const CommandRun r = run_hydroid("inspect --json --map p_bar=pS --unit p_bar=kPa " + fixture + " 2>/dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["signals"][1]["name"], "pS");
  EXPECT_NEAR(j["signals"][1]["max"].get<double>(), 1e5, 1e-9);  // 100 kPa
}

TEST(InspectCommand, AnyColumnTakesAnyKnownUnitAndAnyHold) {
  // A two-tank level record: `y` is a level sensor's voltage; no model binds it here, so it loads in V.
  const std::string path = ::testing::TempDir() + "hydroid_inspect_level_" + std::to_string(::getpid()) + ".csv";
  { std::FILE* f = std::fopen(path.c_str(), "w"); std::fputs("t,y,u\n0,1.5,0\n0.1,2.5,1\n0.2,2.0,0\n", f); std::fclose(f); }
  const CommandRun r = run_hydroid("inspect --json --unit y=V --hold u=linear --hold y=zero_order " + path + " 2>&1");
  std::remove(path.c_str());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["signals"][0]["name"], "y");
  EXPECT_EQ(j["signals"][0]["hold"], "zero_order");
  EXPECT_EQ(j["signals"][0]["hold_source"], "configuration");
  EXPECT_EQ(j["signals"][1]["hold"], "linear");
  EXPECT_NEAR(j["signals"][0]["max"].get<double>(), 2.5, 1e-12);
  const std::string dump = j["signals"][0].dump();
  EXPECT_THAT(dump, HasSubstr("\"V\""));
}

TEST(InspectCommand, BadInputExitsWithCode2AndNamesFileLineColumn) {
  const std::string bad = std::string(HYDROID_SOURCE_DIR) + "/tests/data/fixtures/bad_cell.csv";
  const CommandRun r = run_hydroid("inspect " + bad + " 2>&1 >/dev/null");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("bad_cell.csv:4:2: expected a number in column 'u', found 'oops'"));

  const CommandRun missing = run_hydroid("inspect /nonexistent/none.csv 2>&1 >/dev/null");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.output, HasSubstr("/nonexistent/none.csv: cannot open data file"));

  const CommandRun bad_flag = run_hydroid("inspect --map nonsense " + fixture + " 2>&1 >/dev/null");
  EXPECT_EQ(bad_flag.exit_code, 2);
  EXPECT_THAT(bad_flag.output, HasSubstr("--map 'nonsense': expected COLUMN=VALUE"));
}

}  // namespace
}  // namespace hydroid
