// hydroid batch with "kind": "diagnose": two rigs recorded with and without Coulomb friction,
// diagnosed against a model that lacks it (candidates: coulomb_friction). The summary carries each
// item's verdict ("missing: coulomb_friction" where the data have it, "no significant discrepancy"
// where they do not), and each item's diagnosis JSON and extended parameter file equal what
// `hydroid diagnose --json -o` writes for the same configuration alone (but the run's timings).

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/batch/batch_test_files.h"
#include "tests/support/command_line.h"

namespace hydroid {
namespace {

namespace fs = std::filesystem;
using namespace batch_test;
using test_support::run_hydroid;

const char* kDiagnoseTemplate = R"({
  "model": "system",
  "options": {"system": "actuator", "effects": ["internal_leakage", "viscous_friction"]},
  "experiments": ["A_est.csv"],
  "validation": ["A_val.csv"],
  "free": {
    "friction.viscous_coefficient": {"start": 2000, "lower": 0, "upper": 20000},
    "cylinder.leakage_coefficient": {"start": 1e-11}
  },
  "signals": {"y": {}, "pA": {}, "pB": {}},
  "solver": {"max_iterations": 60}
})";

/// A diagnosis report without the fields that time the run.
nlohmann::ordered_json without_report_timings(const fs::path& path) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(read(path));
  j.erase("wall_seconds");
  for (auto& round : j["rounds"])
    for (auto& candidate : round["candidates"]) candidate.erase("fit_seconds");
  return j;
}

TEST(BatchDiagnose, VerdictPerItemAndTheFilesOfHydroidDiagnoseAlone) {
  const fs::path dir = fs::temp_directory_path() / ("hydroid_batch_diagnose_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // Rig A has 900 N of Coulomb friction, rig B none (generate_spec's record with the friction
  // switched off); estimation and validation records differ in their noise seed.
  int seed = 70;
  for (const char* rig : {"A", "B"}) {
    for (const char* role : {"est", "val"}) {
      nlohmann::json spec = nlohmann::json::parse(generate_spec(std::string(rig) + "_" + role, 2e-11, 3000.0, ++seed));
      spec["parameters"]["friction.coulomb_force"] = 900.0;
      spec["effects"]["coulomb_friction"] = std::string(rig) == "A";
      write(dir / "spec.json", spec.dump());
      const auto run = run_hydroid("generate " + (dir / "spec.json").string() + " -o " + dir.string());
      ASSERT_EQ(run.code, 0) << run.output;
    }
  }
  write(dir / "template.json", kDiagnoseTemplate);
  write(dir / "manifest.json", R"({
    "kind": "diagnose", "configuration": "template.json", "output": "out",
    "globs": [{"experiments": "{rig}_est.csv", "validation": "{rig}_val.csv"}],
    "summary": {"parameters": ["friction.coulomb_force"]},
    "diagnose": {"threads": 1, "candidates": ["coulomb_friction"]}})");
  const auto batch = run_hydroid("batch " + (dir / "manifest.json").string() + " --jobs 2");
  ASSERT_EQ(batch.code, 0) << batch.output;

  const nlohmann::json summary = nlohmann::json::parse(read(dir / "out" / "summary.json"));
  ASSERT_EQ(summary["rows"].size(), 2u);
  EXPECT_EQ(summary["rows"][0]["item"], "A");
  EXPECT_EQ(summary["rows"][0]["verdict"], "missing: coulomb_friction");
  EXPECT_EQ(summary["rows"][1]["verdict"], "no significant discrepancy");
  // The extended model of rig A found the friction: 900 N within 3 standard errors.
  const nlohmann::json& fc = summary["rows"][0]["parameters"]["friction.coulomb_force"];
  EXPECT_LT(std::abs(fc["value"].get<double>() - 900.0), 3.0 * fc["standard_error"].get<double>()) << fc;
  EXPECT_THAT(read(dir / "out" / "summary.csv"), ::testing::HasSubstr(",verdict,"));

  // Rig A alone, with hydroid diagnose on the template (it names rig A's records).
  const auto alone = run_hydroid("diagnose " + (dir / "template.json").string() + " --candidates coulomb_friction" +
                                 " --threads 1 --quiet --json " + (dir / "alone.diagnosis.json").string() + " -o " +
                                 (dir / "alone.params.json").string());
  ASSERT_EQ(alone.code, 0) << alone.output;
  EXPECT_EQ(without_report_timings(dir / "out" / "A.diagnosis.json").dump(2),
            without_report_timings(dir / "alone.diagnosis.json").dump(2));
  EXPECT_EQ(without_timings(dir / "out" / "A.extended.params.json").dump(2),
            without_timings(dir / "alone.params.json").dump(2));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hydroid
