// hydroid batch end to end on three small items, one of them bad: the two good parameter files are
// written, the bad item's located error and exit class are in the summary, the batch exits 2; a
// rerun skips the good items (their files untouched); a recording made newer reruns its item only,
// a template made newer every item;
// and every good output equals what `hydroid fit` writes for the same configuration alone.
// Recordings: `hydroid generate` (Rosenbrock reference on a 10x finer grid, seeded noise), 1.2 s
// at 500 Hz, so each fit takes a fraction of a second.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/batch/batch_test_files.h"
#include "tests/support/command_line.h"

namespace hydroid {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using test_support::run_hydroid;
using namespace batch_test;

const char* kManifest = R"({
  "kind": "fit",
  "configuration": "config/template.fit.json",
  "output": "out",
  "items": [
    {"rig": "rig1", "date": "2026-12-01", "experiments": ["config/data/rig1_day1.csv"]},
    {"rig": "rig1", "date": "2026-12-02", "experiments": ["config/data/rig1_day2.csv"]},
    {"rig": "rig2", "date": "2026-12-01", "experiments": ["config/data/rig2_day1.csv"]}
  ],
  "summary": {"parameters": ["cylinder.leakage_coefficient", "friction.viscous_coefficient"]}
}
)";

class BatchCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("hydroid_batch_command_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "config" / "data");
    write(dir_ / "spec1.json", generate_spec("rig1_day1", 2.0e-11, 3000.0, 41));
    write(dir_ / "spec2.json", generate_spec("rig1_day2", 2.2e-11, 3100.0, 42));
    for (const char* spec : {"spec1.json", "spec2.json"}) {
      const auto run = run_hydroid("generate " + (dir_ / spec).string() + " -o " + (dir_ / "config" / "data").string());
      ASSERT_EQ(run.code, 0) << run.output;
    }
    write_bad_record(dir_ / "config" / "data" / "rig1_day1.csv", dir_ / "config" / "data" / "rig2_day1.csv");
    write(dir_ / "config" / "template.fit.json", kTemplate);
    write(dir_ / "manifest.json", kManifest);
    first_ = run_hydroid("batch " + (dir_ / "manifest.json").string());
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static nlohmann::json summary() { return nlohmann::json::parse(read(dir_ / "out" / "summary.json")); }

  static fs::path dir_;
  static test_support::CommandRun first_;
};
fs::path BatchCommand::dir_;
test_support::CommandRun BatchCommand::first_;

TEST_F(BatchCommand, GoodItemsWrittenBadItemRecordedWithItsFileAndExitClass) {
  EXPECT_EQ(first_.code, 2) << first_.output;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "rig1_2026-12-01.params.json")) << first_.output;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "rig1_2026-12-02.params.json"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "rig2_2026-12-01.params.json"));
  // Progress on stderr: done / failed / remaining and an ETA.
  EXPECT_THAT(first_.output, HasSubstr("batch: 3/3 (2 done, 0 skipped, 1 failed), 0 remaining"));
  EXPECT_THAT(first_.output, HasSubstr("remaining, ETA "));

  const nlohmann::json s = summary();
  EXPECT_EQ(s["done"], 2);
  EXPECT_EQ(s["failed"], 1);
  const nlohmann::json& bad = s["rows"][2];
  EXPECT_EQ(bad["item"], "rig2_2026-12-01");
  EXPECT_EQ(bad["status"], "failed");
  EXPECT_EQ(bad["exit_class"], 2);
  // The CSV reader's message: the file, line 5, column 2 (the bad cell), what was expected.
  EXPECT_THAT(bad["error"].get<std::string>(),
              HasSubstr("rig2_day1.csv:5:2: expected a number in column 'u', found 'oops'"));

  const std::string csv = read(dir_ / "out" / "summary.csv");
  EXPECT_THAT(csv, HasSubstr("item,rig,date,test,status,exit_class,output,cylinder.leakage_coefficient,"
                             "cylinder.leakage_coefficient.standard_error,friction.viscous_coefficient,"
                             "friction.viscous_coefficient.standard_error,error,note\n"));
  EXPECT_THAT(csv, HasSubstr("\nrig2_2026-12-01,rig2,2026-12-01,,failed,2,,,,,,"));
  EXPECT_THAT(csv, HasSubstr("rig2_day1.csv:5:2: expected a number in column 'u'"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "summary" / "index.html"));
}

TEST_F(BatchCommand, FittedValuesInTheSummaryAreTheTruthWithinThreeStandardErrors) {
  const nlohmann::json s = summary();
  const double truth_leakage[] = {2.0e-11, 2.2e-11}, truth_viscous[] = {3000.0, 3100.0};
  for (int i = 0; i < 2; ++i) {
    const nlohmann::json& p = s["rows"][i]["parameters"];
    const nlohmann::json& leakage = p["cylinder.leakage_coefficient"];
    const nlohmann::json& viscous = p["friction.viscous_coefficient"];
    EXPECT_LT(std::abs(leakage["value"].get<double>() - truth_leakage[i]), 3 * leakage["standard_error"].get<double>());
    EXPECT_LT(std::abs(viscous["value"].get<double>() - truth_viscous[i]), 3 * viscous["standard_error"].get<double>());
  }
}

/// A parameter file without its timings (without_timings) and what differs between a batch item and
/// the same configuration written to a file ("configuration_file": the template's path vs the file's).
nlohmann::ordered_json comparable(const fs::path& path) {
  nlohmann::ordered_json j = without_timings(path);
  j["fit_configuration"].erase("configuration_file");
  return j;
}

TEST_F(BatchCommand, EachOutputEqualsHydroidFitOnTheItemAlone) {
  for (const std::string day : {"1", "2"}) {
    // The template with the item's recording, written beside it (paths are relative to it).
    nlohmann::ordered_json config = nlohmann::ordered_json::parse(kTemplate);
    config["experiments"][0] = "data/rig1_day" + day + ".csv";
    const fs::path file = dir_ / "config" / ("alone" + day + ".fit.json");
    write(file, config.dump(2));
    const fs::path alone = dir_ / ("alone" + day + ".params.json");
    const auto run = run_hydroid("fit " + file.string() + " -o " + alone.string() + " --quiet");
    ASSERT_EQ(run.code, 0) << run.output;
    const fs::path batch = dir_ / "out" / ("rig1_2026-12-0" + day + ".params.json");
    EXPECT_EQ(comparable(batch).dump(2), comparable(alone).dump(2)) << batch;
  }
}

TEST_F(BatchCommand, RerunSkipsUpToDateItemsAndRetriesTheFailedOne) {
  const fs::path out1 = dir_ / "out" / "rig1_2026-12-01.params.json";
  const fs::path out2 = dir_ / "out" / "rig1_2026-12-02.params.json";
  const auto t1 = fs::last_write_time(out1), t2 = fs::last_write_time(out2);
  const std::string before = read(out1);
  const auto rerun = run_hydroid("batch " + (dir_ / "manifest.json").string() + " --jobs 2");
  EXPECT_EQ(rerun.code, 2) << rerun.output;
  nlohmann::json s = summary();
  EXPECT_EQ(s["skipped"], 2);
  EXPECT_EQ(s["done"], 0);
  EXPECT_EQ(s["failed"], 1);
  EXPECT_EQ(fs::last_write_time(out1), t1);
  EXPECT_EQ(fs::last_write_time(out2), t2);
  EXPECT_EQ(read(out1), before);
  // A skipped item's values still reach the summary (read back from its file).
  EXPECT_TRUE(s["rows"][0]["parameters"].contains("cylinder.leakage_coefficient"));

  // A recording newer than its output: that item runs again, the other stays skipped.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  fs::last_write_time(dir_ / "config" / "data" / "rig1_day2.csv", fs::file_time_type::clock::now());
  const auto third = run_hydroid("batch " + (dir_ / "manifest.json").string() + " --quiet");
  EXPECT_EQ(third.code, 2) << third.output;
  s = summary();
  EXPECT_EQ(s["skipped"], 1);
  EXPECT_EQ(s["done"], 1);
  EXPECT_EQ(s["rows"][1]["status"], "done");
  EXPECT_EQ(fs::last_write_time(out1), t1);
  EXPECT_GT(fs::last_write_time(out2), t2);

  // A template newer than every output: every item runs again.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  fs::last_write_time(dir_ / "config" / "template.fit.json", fs::file_time_type::clock::now());
  const auto fourth = run_hydroid("batch " + (dir_ / "manifest.json").string() + " --quiet");
  EXPECT_EQ(fourth.code, 2) << fourth.output;
  s = summary();
  EXPECT_EQ(s["skipped"], 0);
  EXPECT_EQ(s["done"], 2);
  EXPECT_GT(fs::last_write_time(out1), t1);
}

TEST_F(BatchCommand, TwoJobsWriteTheSameFilesAsOne) {
  nlohmann::json manifest = nlohmann::json::parse(kManifest);
  manifest["output"] = "out_jobs2";
  write(dir_ / "manifest_jobs2.json", manifest.dump(2));
  const auto run = run_hydroid("batch " + (dir_ / "manifest_jobs2.json").string() + " --jobs 2 --quiet");
  EXPECT_EQ(run.code, 2) << run.output;
  for (const char* name : {"rig1_2026-12-01.params.json", "rig1_2026-12-02.params.json"}) {
    EXPECT_EQ(without_timings(dir_ / "out" / name).dump(2), without_timings(dir_ / "out_jobs2" / name).dump(2)) << name;
  }
}

TEST_F(BatchCommand, ManifestBesideTheTemplateRunsFromItsOwnFolder) {
  // `cd config && hydroid batch here.json`: the template's path has no folder part
  // ("template.fit.json"), and the item's recording is still found and fitted as from elsewhere.
  write(dir_ / "config" / "here.json",
        R"({"configuration": "template.fit.json", "output": "out_here",
            "items": [{"rig": "rig1", "date": "2026-12-01", "experiments": ["data/rig1_day1.csv"]}]})");
  const fs::path before = fs::current_path();
  fs::current_path(dir_ / "config");
  const auto run = run_hydroid("batch here.json --quiet --gnuplot ''");
  fs::current_path(before);
  EXPECT_EQ(run.code, 0) << run.output;
  const std::string name = "rig1_2026-12-01.params.json";
  ASSERT_TRUE(fs::exists(dir_ / "config" / "out_here" / name)) << run.output;
  EXPECT_EQ(nlohmann::json::parse(read(dir_ / "config" / "out_here" / name))["parameters"].dump(2),
            nlohmann::json::parse(read(dir_ / "out" / name))["parameters"].dump(2));
}

TEST(BatchManifest, ErrorsNameTheManifestLineAndKey) {
  const fs::path dir = fs::temp_directory_path() / ("hydroid_batch_manifest_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write(dir / "template.fit.json", kTemplate);
  const std::string head = "{\"configuration\": \"template.fit.json\", \"output\": \"out\", ";
  struct Case {
    std::string file, text, expected;  // expected: after the manifest's own path
  };
  const std::vector<Case> cases = {
      {"typo.json", "{\n  \"configuration\": \"template.fit.json\",\n  \"output\": \"out\",\n  \"itemz\": []\n}\n",
       ":4:12: at /itemz: unknown key \"itemz\" (did you mean \"items\"?)"},
      {"nomatch.json", head + "\n \"globs\": [{\"experiments\": \"data/{rig}/{date}.csv\"}]}\n",
       ":2:28: at /globs/0/experiments: pattern \"data/{rig}/{date}.csv\" matches no file"},
      {"twice.json",
       head + "\"items\": [\n {\"rig\": \"A\", \"experiments\": [\"a.csv\"]},\n {\"rig\": \"A\", \"experiments\": [\"b.csv\"]}]}\n",
       ":3:2: at /items/1: item name \"A\" repeats the item of /items/0 (" + (dir / "twice.json").string() + ":2:2)"},
      // An item's own problem fails that item (exit class 2), not the manifest.
      {"count.json", head + "\"items\": [\n {\"name\": \"two\", \"experiments\": [\"a.csv\", \"b.csv\"]}]}\n",
       ":2:2, /items/0): gives 2 \"experiments\" recording(s), but the configuration " +
           (dir / "template.fit.json").string() + " has 1"},
  };
  for (const Case& c : cases) {
    write(dir / c.file, c.text);
    const auto run = run_hydroid("batch " + (dir / c.file).string() + " --quiet");
    EXPECT_EQ(run.code, 2) << c.file;
    EXPECT_THAT(run.output, HasSubstr((dir / c.file).string() + c.expected)) << c.file;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hydroid
