// A whole-system fit from files, end to end: CSV experiments and a `hydroid fit` configuration with
// "model": "system" -> read_fit_config (the fit engine's parser) -> setup_from_config ->
// run_system_fit -> parameter file written and read back. Configuration errors carry file:line:col.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>

#include "ident/system_fit/system_fitter.h"
#include "tests/system_fit/toy_cylinder.h"
#include "tests/testing/fit_data.h"

namespace hydroid::system_fit {
namespace {

using testing::ToyCylinder;
using ::testing::HasSubstr;

namespace fs = std::filesystem;

void write_csv(const Experiment& e, const fs::path& path) {
  std::ofstream out(path);
  out << "t";
  for (const auto& s : e.signals) out << "," << s.name;
  out << "\n" << std::setprecision(17);
  for (std::size_t k = 0; k < e.time.size(); ++k) {
    out << e.time[k];
    for (const auto& s : e.signals) out << "," << s.values[k];
    out << "\n";
  }
}

Experiment toy_experiment(double duration, unsigned seed) {
  std::vector<double> p;
  for (const auto& row : ToyCylinder::declaration().parameters) p.push_back(row.default_value);
  testing::SyntheticSpec spec;
  spec.label = "toy";
  spec.time = testing::uniform_time(duration, 2000.0);
  spec.inputs["u"] = testing::multisine(spec.time, {1.1, 3.3, 9.7, 23.0, 47.0, 79.0}, 0.05, seed);
  spec.inputs["pS"] = {10e6};  // regulated: not recorded, given in the configuration
  spec.outputs = {"y", "pA", "pB"};
  spec.noise = {{"y", 2e-5}, {"pA", 5e4}, {"pB", 5e4}};
  spec.seed = seed;
  return testing::make_synthetic(ToyCylinder(EffectSet{Effect::coulomb_friction}), p, spec);
}

class SystemFitFromFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    static const bool registered = testing::register_toy_cylinder_fit();
    ASSERT_TRUE(registered);
    dir_ = fs::temp_directory_path() / ("hydroid_system_fit_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    write_csv(toy_experiment(0.6, 1), dir_ / "estimation.csv");
    write_csv(toy_experiment(0.4, 2), dir_ / "validation.csv");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write_config(const std::string& options) {
    const std::string text = R"({
  "model": "system",
  "options": )" + options + R"(,
  "experiments": [{"path": "estimation.csv"}],
  "validation": [{"path": "validation.csv"}],
  "free": {
    "oil.bulk_modulus": {"start": 0.8e9},
    "load.mass": {"start": 80, "lower": 25, "upper": 200},
    "valve.flow_coefficient": {"start": 6e-8}
  },
  "fixed": {"friction.coulomb_force": 100},
  "signals": {"y": {"sigma": 2e-5}, "pA": {"sigma": 5e4}, "pB": {"sigma": 5e4}},
  "solver": {"max_iterations": 40}
})";
    const fs::path path = dir_ / "fit.json";
    std::ofstream(path) << text;
    return path.string();
  }
  fs::path dir_;
};

TEST_F(SystemFitFromFiles, ConfigurationToParameterFile) {
  const std::string config = write_config(
      R"({"system": "toy_cylinder", "effects": ["coulomb_friction"], "inputs": {"pS": 1e7}, "method": "auto"})");
  const SystemFitSetup setup = setup_from_config(fit::read_fit_config(config));
  ASSERT_EQ(setup.estimation.size(), 1u);
  const SystemFitOutcome o = run_system_fit(setup);
  ASSERT_TRUE(o.result.success) << o.result.message;
  // Truth B = 1.2e9, m = 50, Kv = 9e-8 (the declared defaults); 4 sigma.
  const auto& d = ToyCylinder::declaration();
  std::size_t a = 0;
  for (const char* name : {"valve.flow_coefficient", "oil.bulk_modulus", "load.mass"}) {
    const std::size_t i = d.parameter_index(name);
    EXPECT_NEAR(o.result.estimate[i], d.parameters[i].default_value, 4.0 * *o.result.standard_error[a]) << name;
    ++a;
  }
  const fs::path out = dir_ / "fit.params.json";
  write_parameter_set(to_parameter_set(o), out.string(), false);
  const ParameterSet back = read_parameter_set(out.string());
  EXPECT_EQ(back.model, "toy_cylinder");
  ASSERT_NE(back.find("load.mass"), nullptr);
  EXPECT_TRUE(back.find("load.mass")->free);
  EXPECT_TRUE(back.find("load.mass")->standard_error.has_value());
  EXPECT_FALSE(back.find("friction.coulomb_force")->free);
  EXPECT_EQ(back.datasets.size(), 2u);
  EXPECT_EQ(back.fit_quality["system_fit"]["method"], method_name(o.report.method));
  EXPECT_EQ(back.fit_quality["validation"].size(), 3u);
  EXPECT_TRUE(back.effect("coulomb_friction"));
}

TEST_F(SystemFitFromFiles, ErrorsNameTheConfigurationLocation) {
  auto error_of = [&](const std::string& options) {
    try {
      run_system_fit(setup_from_config(fit::read_fit_config(write_config(options))));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // The unknown key's line: "options" is on line 3 of the file.
  EXPECT_THAT(error_of(R"({"system": "toy_cylinder", "inputs": {"pS": 1e7}, "segment": 0.1})"),
              HasSubstr("fit.json:3:"));
  EXPECT_THAT(error_of(R"({"system": "toy_cylinder", "inputs": {"pS": 1e7}, "segmnt_duration": 0.1})"),
              HasSubstr("did you mean \"segment_duration\""));
  EXPECT_THAT(error_of(R"({"system": "toy_cylinder"})"), HasSubstr("lacks input pS"));
  EXPECT_THAT(error_of(R"({"system": "toy_cylinder", "inputs": {"pS": 1e7}, "mode": "closed"})"),
              HasSubstr("no mode 'closed'"));
  EXPECT_THAT(error_of(R"({"system": "toy_cylinder", "inputs": {"pS": 1e7}, "effects": ["mount_compliance"]})"),
              HasSubstr("does not support effect(s) mount_compliance"));
  EXPECT_THAT(error_of(R"({"system": "toy_cylinder", "inputs": {"pZ": 1e7}})"), HasSubstr("has no input 'pZ'"));
}

}  // namespace
}  // namespace hydroid::system_fit
