// "start" in a fit configuration: one parameter file, or several overlaid in order. Fits write
// "component.field" names, so component fits start a whole-system fit as they are; files with the
// old names are translated with a note, and the deprecated prefix/strip_prefix still work.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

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

TEST_F(StartFiles, OldComponentNamesAreTranslatedWithANoteNamingTheFile) {
  const FitConfig c = parse_fit_config(config(R"(["nominal.json", "flows.json", "dynamics.json"])"),
                                       (dir_ / "fit.json").string());
  std::vector<std::string> notes;
  const auto start = read_start_parameters(c, &notes);
  ASSERT_TRUE(start.has_value());
  EXPECT_DOUBLE_EQ(start->value("valve.nominal_flow_PA"), 7.0e-4);  // flows.json's nominal_flow_PA
  EXPECT_DOUBLE_EQ(start->value("valve.delay"), 0.0285);            // dynamics.json's valve_delay
  EXPECT_EQ(start->find("valve_delay"), nullptr);
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_THAT(notes[0], HasSubstr("flows.json: old parameter names read as the current ones "
                                  "(nominal_flow_PA -> valve.nominal_flow_PA)"));
  EXPECT_THAT(notes[1], HasSubstr("dynamics.json: old parameter names read as the current ones (valve_delay -> valve.delay)"));
}

TEST_F(StartFiles, DeprecatedPrefixLeavesCurrentNamesAloneAndSaysSo) {
  write("current.json", R"({"hydroid_parameter_file": 1, "model": "valve_dynamics",
  "parameters": {"valve.delay": {"value": 0.027, "unit": "s"}, "gain": {"value": 2, "unit": "-"}}})");
  const FitConfig c = parse_fit_config(config(R"([{"file": "current.json", "prefix": "valve."}])"),
                                       (dir_ / "fit.json").string());
  std::vector<std::string> notes;
  const auto start = read_start_parameters(c, &notes);
  ASSERT_TRUE(start.has_value());
  EXPECT_DOUBLE_EQ(start->value("valve.delay"), 0.027);  // not "valve.valve.delay"
  EXPECT_DOUBLE_EQ(start->value("valve.gain"), 2.0);     // a name without '.' still gets the prefix
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_THAT(notes[0], HasSubstr("fit.json:2:"));
  EXPECT_THAT(notes[0], HasSubstr("at /start/0: \"prefix\"/\"strip_prefix\" are deprecated"));
  EXPECT_THAT(notes[0], HasSubstr("renamed 1 parameter(s) of"));
}

TEST_F(StartFiles, OldOpeningTableEntriesBelongToTheirPath) {
  write("table.json", R"({"hydroid_parameter_file": 1, "model": "opening_table_PB",
  "parameters": {"nominal_flow_PB": {"value": 6e-4, "unit": "m^3/s"}, "log_increment_0": {"value": -3, "unit": "-"},
                 "spool_0": {"value": 0.1, "unit": "-"}}})");
  const FitConfig c = parse_fit_config(config(R"("table.json")"), (dir_ / "fit.json").string());
  const auto start = read_start_parameters(c);
  ASSERT_TRUE(start.has_value());
  EXPECT_DOUBLE_EQ(start->value("valve.nominal_flow_PB"), 6e-4);
  EXPECT_DOUBLE_EQ(start->value("opening_PB.log_increment_0"), -3.0);
  EXPECT_DOUBLE_EQ(start->value("opening_PB.spool_0"), 0.1);
}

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
