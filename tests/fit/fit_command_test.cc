// `hydroid fit` end to end: CSV data and a configuration on disk, the parameter file written and read
// back, exit codes 0 (ok), 2 (bad configuration, existing output without --force).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "friction_data.h"
#include "ident/data/csv_writer.h"
#include "ident/params/parameter_set.h"
#include "tests/support/command_line.h"

namespace hydroid::fit {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using test_support::CommandRun;
CommandRun run(const std::string& args) { return test_support::run_hydroid(args); }

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

class FitCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hydroid_fit_command_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const testing::FrictionTruth truth;
    write_csv((dir_ / "est.csv").string(), testing::friction_experiment("est", truth, false, 11, 0.12, 0.4, 0.04, 1.7));
    write_csv((dir_ / "val.csv").string(), testing::friction_experiment("val", truth, false, 23, 0.08, 0.25, 0.06, 1.1));
    // The data's friction law smooths sign(v) over 1 mm/s (friction.h's default): the fit uses that law.
    write_text(dir_ / "fit.json", R"({
  "model": "friction_force_balance", "options": {"regularisation_velocity": 1e-3},
  "experiments": [{"path": "est.csv"}],
  "validation": ["val.csv"],
  "free": {"friction.static_force": {"start": 1000, "lower": 0, "upper": 5000},
           "friction.coulomb_force": {"start": 700, "lower": 0, "upper": 5000},
           "friction.stribeck_velocity": {"start": 0.03, "lower": 0.001, "upper": 0.2},
           "friction.viscous_coefficient": {"start": 2000, "lower": 0, "upper": 20000},
           "load.moving_mass": {"start": 100, "lower": 0, "upper": 1000},
           "load.force_offset": {"start": 0, "lower": -3000, "upper": 3000}},
  "fixed": {"cylinder.area_A": 7.854e-3, "cylinder.area_B": 5.027e-3},
  "signals": {"friction_force": {"sigma": 186.0}}
})");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(FitCommand, WritesParameterFileWithProvenanceAndQuality) {
  const std::string out = (dir_ / "friction.params.json").string();
  const CommandRun r = run("fit " + (dir_ / "fit.json").string() + " -o " + out);
  std::cout << r.output;
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("friction.static_force"));
  EXPECT_THAT(r.output, HasSubstr("fit quality, validation data"));
  const ParameterSet set = read_parameter_set(out);
  EXPECT_EQ(set.model, "friction");
  // Same data as FrictionFit.RecoversSymmetricMapFromNearStart: within 5 % (there sigma ~1.3 %).
  EXPECT_NEAR(set.value("friction.static_force"), 1200.0, 60.0);
  EXPECT_NEAR(set.value("friction.coulomb_force"), 800.0, 24.0);
  const Parameter* fs_param = set.find("friction.static_force");
  ASSERT_NE(fs_param, nullptr);
  EXPECT_TRUE(fs_param->free);
  ASSERT_TRUE(fs_param->standard_error.has_value());
  EXPECT_GT(*fs_param->standard_error, 0.0);
  EXPECT_FALSE(set.find("cylinder.area_A")->free);
  ASSERT_EQ(set.datasets.size(), 2u);
  EXPECT_EQ(set.datasets[0].sha256.size(), 64u);
  EXPECT_EQ(set.fit_configuration["model"], "friction_force_balance");
  ASSERT_TRUE(set.fit_quality.contains("validation"));
  EXPECT_GT(set.fit_quality["validation"][0]["fit_percent"].get<double>(), 70.0);
  EXPECT_EQ(set.correlation["names"].size(), 6u);

  // The file exists now: without --force the command refuses (exit 2) and names it.
  const CommandRun again = run("fit " + (dir_ / "fit.json").string() + " -o " + out + " --quiet");
  EXPECT_EQ(again.code, 2) << again.output;
  EXPECT_THAT(again.output, HasSubstr(out));
  const CommandRun forced = run("fit " + (dir_ / "fit.json").string() + " -o " + out + " --quiet --force --report " +
                                (dir_ / "report").string());
  EXPECT_EQ(forced.code, 0) << forced.output;
  EXPECT_TRUE(fs::exists(dir_ / "report" / "index.html")) << forced.output;
}

TEST_F(FitCommand, BadConfigurationExitsTwoNamingTheLocation) {
  write_text(dir_ / "bad.json", R"({
  "model": "friction_force_balance",
  "experiments": ["est.csv"],
  "free": {"coulomb_forse": {}}
})");
  const CommandRun r = run("fit " + (dir_ / "bad.json").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("bad.json:4:29: at /free/coulomb_forse"));
  EXPECT_THAT(r.output, HasSubstr("did you mean \"friction.coulomb_force\""));
  EXPECT_FALSE(fs::exists(dir_ / "bad.params.json"));
}

TEST_F(FitCommand, ListsModels) {
  const CommandRun r = run("fit --list-models");
  EXPECT_EQ(r.code, 0);
  EXPECT_THAT(r.output, HasSubstr("friction_force_balance"));
}

}  // namespace
}  // namespace hydroid::fit
