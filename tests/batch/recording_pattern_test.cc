// Recording patterns of a batch manifest: {KEY} captures, wildcards, the walk below the fixed
// folders, filling a second pattern from the captures, and the messages for ill-formed patterns.
#include "ident/batch/recording_pattern.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace hydroid::batch {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class RecordingPattern : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hydroid_pattern_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    for (const char* f : {"data/A/2026-12-01_sine.csv", "data/A/2026-12-02_sine.csv", "data/B/2026-12-01_sine.csv",
                          "data/B/2026-12-01_sine.json", "data/B/old/2026-11-01_sine.csv", "data/notes.csv"}) {
      fs::create_directories((dir_ / f).parent_path());
      std::ofstream(dir_ / f) << "t\n";
    }
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(RecordingPattern, CapturesKeysPerSegmentInPathOrder) {
  std::string problem;
  const auto m = expand_pattern("data/{rig}/{date}_sine.csv", dir_.string(), &problem);
  ASSERT_EQ(problem, "");
  ASSERT_EQ(m.size(), 3u);  // not the sidecar, not data/B/old/ (one folder level), not data/notes.csv
  EXPECT_EQ(m[0].path, (dir_ / "data/A/2026-12-01_sine.csv").string());
  EXPECT_EQ(m[0].keys.at("rig"), "A");
  EXPECT_EQ(m[0].keys.at("date"), "2026-12-01");
  EXPECT_EQ(m[1].keys.at("date"), "2026-12-02");
  EXPECT_EQ(m[2].keys.at("rig"), "B");
}

TEST_F(RecordingPattern, StarAndQuestionMarkMatchWithinOneSegment) {
  std::string problem;
  EXPECT_EQ(expand_pattern("data/*/*.csv", dir_.string(), &problem).size(), 3u);
  EXPECT_EQ(expand_pattern("data/?/2026-12-0?_sine.csv", dir_.string(), &problem).size(), 3u);
  EXPECT_EQ(expand_pattern("data/*/*/*.csv", dir_.string(), &problem).size(), 1u);
  EXPECT_EQ(expand_pattern("data/notes.csv", dir_.string(), &problem).size(), 1u);
  EXPECT_EQ(expand_pattern("nothing/{rig}.csv", dir_.string(), &problem).size(), 0u);
  EXPECT_EQ(problem, "");
}

TEST_F(RecordingPattern, ShortestCaptureLetsTheRestMatch) {
  std::string problem;
  const auto m = expand_pattern("data/A/{date}_{test}.csv", dir_.string(), &problem);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].keys.at("date"), "2026-12-01");
  EXPECT_EQ(m[0].keys.at("test"), "sine");
}

TEST_F(RecordingPattern, IllFormedPatternsSayWhy) {
  std::string problem;
  expand_pattern("data/{rig/x.csv", dir_.string(), &problem);
  EXPECT_THAT(problem, HasSubstr("unclosed '{'"));
  expand_pattern("data/{machine}/x.csv", dir_.string(), &problem);
  EXPECT_THAT(problem, HasSubstr("unknown key {machine}"));
  expand_pattern("data/{rig}/{rig}.csv", dir_.string(), &problem);
  EXPECT_THAT(problem, HasSubstr("key {rig} appears twice"));
}

TEST(FillPattern, ReplacesKeysAndRefusesWildcardsAndUnknownKeys) {
  std::string problem;
  EXPECT_EQ(fill_pattern("v/{rig}/{date}_check.csv", {{"rig", "A"}, {"date", "2026-12-01"}}, &problem),
            "v/A/2026-12-01_check.csv");
  EXPECT_EQ(problem, "");
  EXPECT_EQ(fill_pattern("v/{test}.csv", {{"rig", "A"}}, &problem), "");
  EXPECT_THAT(problem, HasSubstr("names {test}, which the recording pattern does not capture"));
  fill_pattern("v/*.csv", {}, &problem);
  EXPECT_THAT(problem, HasSubstr("may hold only {KEY}"));
}

}  // namespace
}  // namespace hydroid::batch
