// "start" in a fit configuration: one parameter file, or several overlaid in order with their names
// renamed (prefix, strip_prefix), so component fits can start a whole-system fit.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "ident/core/input_error.h"
#include "ident/fit/fit_config.h"
#include "ident/params/parameter_set.h"

namespace hydroid::fit {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class StartFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hydroid_start_files_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    write("nominal.json", R"({"hydroid_parameter_file": 1, "model": "boom", "effects": {"coulomb_friction": true},
  "parameters": {"valve.delay": {"value": 0.03, "unit": "s"}, "valve.nominal_flow_PA": {"value": 6.667e-4, "unit": "m^3/s"},
                 "friction.coulomb_force": {"value": 6000, "unit": "N"}}})");
    write("flows.json", R"({"hydroid_parameter_file": 1, "model": "directional_valve",
  "parameters": {"nominal_flow_PA": {"value": 7.0e-4, "unit": "m^3/s"}}})");
    write("dynamics.json", R"({"hydroid_parameter_file": 1, "model": "valve_dynamics",
  "parameters": {"valve_delay": {"value": 0.0285, "unit": "s"}}})");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& name, const std::string& text) { std::ofstream(dir_ / name) << text; }
  std::string config(const std::string& start) {
    return R"({"model": "friction_force_balance", "experiments": ["data.csv"],
  "start": )" + start + "}";
  }
  fs::path dir_;
};

TEST_F(StartFiles, LaterFilesOverrideEarlierOnesWithRenamedParameters) {
  const FitConfig c = parse_fit_config(
      config(R"(["nominal.json", {"file": "flows.json", "prefix": "valve."},
            {"file": "dynamics.json", "prefix": "valve.", "strip_prefix": "valve_"}])"),
      (dir_ / "fit.json").string());
  ASSERT_EQ(c.start_files.size(), 3u);
  const auto start = read_start_parameters(c);
  ASSERT_TRUE(start.has_value());
  EXPECT_EQ(start->model, "boom");
  EXPECT_DOUBLE_EQ(start->value("valve.nominal_flow_PA"), 7.0e-4);  // from flows.json
  EXPECT_DOUBLE_EQ(start->value("valve.delay"), 0.0285);            // from dynamics.json, renamed
  EXPECT_DOUBLE_EQ(start->value("friction.coulomb_force"), 6000.0);  // kept from nominal.json
  EXPECT_TRUE(start->effect("coulomb_friction"));
}

TEST_F(StartFiles, OneFileAsAStringStillWorks) {
  const FitConfig c = parse_fit_config(config(R"("nominal.json")"), (dir_ / "fit.json").string());
  const auto start = read_start_parameters(c);
  ASSERT_TRUE(start.has_value());
  EXPECT_DOUBLE_EQ(start->value("valve.delay"), 0.03);
  EXPECT_FALSE(read_start_parameters(parse_fit_config(R"({"model": "m", "experiments": ["d.csv"]})", "x.json")));
}

TEST_F(StartFiles, BadEntriesNameTheirLocation) {
  auto error_of = [&](const std::string& start) {
    try {
      const FitConfig c = parse_fit_config(config(start), (dir_ / "fit.json").string());
      read_start_parameters(c);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_of(R"([{"prefix": "valve."}])"), HasSubstr("needs \"file\""));
  EXPECT_THAT(error_of(R"([{"file": "flows.json", "prefx": "valve."}])"), HasSubstr("did you mean \"prefix\""));
  EXPECT_THAT(error_of(R"([42])"), HasSubstr("fit.json:2:"));
  EXPECT_THAT(error_of(R"(["nominal.json", "missing.json"])"), HasSubstr("missing.json"));
}

}  // namespace
}  // namespace hydroid::fit
