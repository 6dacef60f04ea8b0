// Fit kinds register themselves (ident/fit/fit_kind.h, one file each in ident/fit_kinds/): the
// engine, `hydroid fit` and batch find them by the configuration's "model" without a list of
// names anywhere else; every bundled fit configuration names a registered kind.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "ident/core/input_error.h"
#include "ident/fit/fit_config.h"
#include "ident/fit/fit_kind.h"

namespace hydroid::fit {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::set<std::string> registration_files() {
  std::set<std::string> ids;
  for (const auto& entry : fs::directory_iterator(fs::path(HYDROID_SOURCE_DIR) / "ident" / "fit_kinds"))
    if (entry.path().extension() == ".cc") ids.insert(entry.path().stem().string());
  return ids;
}

TEST(FitKinds, EveryRegistrationFileIsAKindOfItsName) {
  const std::set<std::string> files = registration_files();
  std::set<std::string> names;
  for (const FitKind* kind : registered_fit_kinds()) {
    names.insert(kind->name);
    EXPECT_FALSE(kind->description.empty()) << kind->name;
    EXPECT_TRUE(kind->run) << kind->name;
    EXPECT_TRUE(kind->make_model != nullptr || !kind->not_an_engine_model.empty()) << kind->name;
  }
  EXPECT_EQ(builtin_fit_kind_anchors(), files.size());
  EXPECT_EQ(names, files);
  EXPECT_EQ(files.size(), 7u);  // five components, system, frequency
}

TEST(FitKinds, EveryBundledConfigurationNamesARegisteredKind) {
  int configurations = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(HYDROID_SOURCE_DIR) / "fits")) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".json" || name.find(".params.") != std::string::npos) continue;
    const FitConfig config = read_fit_config(entry.path().string());
    EXPECT_NE(find_fit_kind(config.model), nullptr) << name << ": " << config.model;
    ++configurations;
  }
  EXPECT_GE(configurations, 10);
}

TEST(FitKinds, AnUnknownModelIsLocatedWithTheNearestKind) {
  const FitConfig config =
      parse_fit_config(R"({"model": "valve_dynamic", "experiments": ["a.csv"]})", "spool.json");
  try {
    fit_kind(config.model, config.locator, "/model");
    FAIL() << "an unknown kind was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("spool.json:1:11"));
    EXPECT_THAT(e.what(), HasSubstr("unknown model \"valve_dynamic\" (did you mean \"valve_dynamics\"?)"));
    EXPECT_THAT(e.what(), HasSubstr("known: chamber_pressure frequency friction_force_balance"));
  }
}

TEST(FitKinds, TheEngineRefusesAKindItCannotFitAndSaysWhichModuleDoes) {
  const FitConfig config = parse_fit_config(R"({"model": "frequency", "experiments": ["a.csv"]})", "stage.json");
  try {
    make_fit_model(config.model, config.options, config.locator, "/model", "/options");
    FAIL() << "the engine accepted a frequency stage";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("stage.json:1:11"));
    EXPECT_THAT(e.what(), HasSubstr("ident/frequency/frequency_fit.h"));
  }
}

}  // namespace
}  // namespace hydroid::fit
