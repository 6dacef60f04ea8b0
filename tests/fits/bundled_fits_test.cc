// Every fit configuration in fits/ runs through `hydroid fit` on the bundled datasets, recovers the
// truth of datasets/truth/ (read here by the test, never by a fit) within a stated tolerance, and
// reproduces the parameter file committed next to it.
//
// Tolerances. The data carry sensor noise, offsets and quantisation and were integrated by the
// Rosenbrock reference on a finer grid (datasets/README.md); the fits use RK4 or steady-state laws.
// The printed standard errors (0.01-0.5 %) only measure noise; the errors that dominate are
// systematic, so each tolerance names its source:
//   nominal flows   flow-meter offsets of 0.06-0.1 L/min on ~40 L/min: 0.25 %; allowed 0.6 %.
//   spool dynamics  wn and zeta: noise-limited (0.1 %); allowed 1 %. Delay: the stepped command is
//                   interpolated linearly between samples, which delays it by half a sample period
//                   (0.5 ms at 1 kHz, 0.05 ms at 10 kHz); allowed half a sample + 0.1 ms.
//   opening tables  the full-opening value is 1 within 2 %: the fixed nominal flow (from data 4/5,
//                   0.3 %) defines flow at full opening. Between breakpoints the fit is linear and
//                   the truth's table PCHIP, so the inner values differ by up to ~17 % and are
//                   checked only through the validation fit.
//   leakage, bulk   C_L within 5 % (pressure offsets 0.15-0.2 bar bias the leakage flow); the
//                   effective bulk modulus of hose + chamber oil lies between the hoses' 0.7 GPa
//                   and the cylinder's 1.4 GPa.
//   boom friction   Fs, Fc, b within 3 %, vs within 5 % (the Stribeck velocity is the weakest
//                   direction: correlation 0.5 with b); C_L within 5 %. The model matches the
//                   truth's structure, but valve flows and dynamics come from the component fits.
//   actuator        structure and valve dynamics as the truth: noise-limited (residual variance
//                   1.00); 1 % (2 % for the leakage), pressure offsets (truth +0.15 / -0.10 bar)
//                   within 6 mbar = 2 pressure sigmas.
// Reproduction: the committed file equals a fresh fit within 1e-4 relative (same data, same
// configuration; allows for floating-point differences between machines).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ident/params/parameter_set.h"
#include "tests/support/command_line.h"

namespace hydroid {
namespace {

namespace fs = std::filesystem;

struct Expectation {
  std::string parameter;  ///< name in the fitted parameter file
  std::string truth;      ///< name in the truth file ("" = check `lower`..`upper` instead)
  double relative = 0.0;  ///< |fit - truth| <= relative * |truth| + absolute
  double absolute = 0.0;
  double lower = 0.0, upper = 0.0;
};

struct BundledFit {
  std::string config;  ///< fits/NAME.json
  std::string truth;   ///< datasets/truth/NAME.truth.json
  std::vector<Expectation> expected;
  double validation_fit_floor = 0.0;  ///< [%] every validation signal's fit % at least this
};

std::ostream& operator<<(std::ostream& os, const BundledFit& f) { return os << f.config; }

fs::path root() { return fs::path(HYDROID_SOURCE_DIR); }

class BundledFits : public ::testing::TestWithParam<BundledFit> {};

TEST_P(BundledFits, RecoverTheTruthAndReproduceTheCommittedParameterFile) {
  const BundledFit& c = GetParam();
  const fs::path config = root() / "fits" / (c.config + ".json");
  const fs::path committed = root() / "fits" / (c.config + ".params.json");
  const fs::path out =
      fs::temp_directory_path() / ("hydroid_bundled_" + c.config + "_" + std::to_string(::getpid()) + ".json");
  const test_support::CommandRun fit = test_support::run_hydroid("fit " + config.string() + " -o " + out.string() + " --force");
  const std::string& text = fit.output;
  ASSERT_EQ(fit.code, 0) << text;
  std::cout << text;
  const ParameterSet fitted = read_parameter_set(out.string());
  fs::remove(out);

  const ParameterSet truth = read_parameter_set((root() / "datasets/truth" / (c.truth + ".truth.json")).string());
  std::string table = "parameter                      fitted        truth / range\n";
  for (const auto& e : c.expected) {
    const Parameter* p = fitted.find(e.parameter);
    ASSERT_NE(p, nullptr) << e.parameter;
    char line[200];
    if (e.truth.empty()) {
      EXPECT_GE(p->value, e.lower) << e.parameter;
      EXPECT_LE(p->value, e.upper) << e.parameter;
      std::snprintf(line, sizeof line, "%-28s %12.5g   [%g, %g]\n", e.parameter.c_str(), p->value, e.lower, e.upper);
    } else {
      const double t = truth.value(e.truth);
      EXPECT_NEAR(p->value, t, e.relative * std::abs(t) + e.absolute) << e.parameter;
      std::snprintf(line, sizeof line, "%-28s %12.5g   %12.5g  (%+.2f %%)\n", e.parameter.c_str(), p->value, t,
                    100.0 * (p->value - t) / t);
    }
    table += line;
  }
  std::cout << table;
  RecordProperty("recovery", table);

  // Validation fit % of every signal above the floor.
  ASSERT_TRUE(fitted.fit_quality.contains("validation")) << "no validation rows";
  for (const auto& row : fitted.fit_quality["validation"]) {
    EXPECT_GE(row["fit_percent"].get<double>(), c.validation_fit_floor) << row.dump();
  }

  // The committed parameter file is what this configuration produces.
  ASSERT_TRUE(fs::exists(committed)) << committed;
  const ParameterSet stored = read_parameter_set(committed.string());
  for (const auto& p : fitted.parameters) {
    if (!p.free) continue;
    const Parameter* q = stored.find(p.name);
    ASSERT_NE(q, nullptr) << p.name << " missing from " << committed;
    EXPECT_NEAR(q->value, p.value, 1e-4 * std::abs(p.value) + 1e-300) << p.name << " in " << committed;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Fits, BundledFits,
    ::testing::Values(
        BundledFit{"nominal_flow_report_valve", "valve_data4",
                   {{"valve.nominal_flow_PA", "valve.nominal_flow_PA", 0.006},
                    {"valve.nominal_flow_PB", "valve.nominal_flow_PB", 0.006},
                    {"valve.nominal_flow_AT", "valve.nominal_flow_AT", 0.006},
                    {"valve.nominal_flow_BT", "valve.nominal_flow_BT", 0.006}},
                   95.0},
        BundledFit{"valve_dynamics_report_valve", "valve_data3",
                   {{"valve.natural_frequency", "valve.natural_frequency", 0.01},
                    {"valve.damping_ratio", "valve.damping_ratio", 0.01},
                    {"valve.delay", "valve.delay", 0.0, 0.5e-3 + 0.1e-3}},
                   95.0},
        BundledFit{"valve_dynamics_servovalve", "table_valve_step",
                   {{"valve.natural_frequency", "valve.natural_frequency", 0.01},
                    {"valve.damping_ratio", "valve.damping_ratio", 0.01},
                    {"valve.delay", "valve.delay", 0.0, 0.05e-3 + 0.1e-3}},
                   90.0},
        BundledFit{"chamber_pressure_boom", "boom_data4",
                   {{"cylinder.internal_leakage", "cylinder.internal_leakage", 0.05},
                    {"cylinder.bulk_modulus", "", 0.0, 0.0, 0.7e9, 1.4e9}},
                   70.0},
        BundledFit{"opening_table_PA_report_valve", "valve_data1", {{"opening_PA.opening_7", "", 0.0, 0.0, 0.98, 1.02}}, 95.0},
        BundledFit{"opening_table_BT_report_valve", "valve_data1", {{"opening_BT.opening_7", "", 0.0, 0.0, 0.98, 1.02}}, 95.0},
        BundledFit{"opening_table_PB_report_valve", "valve_data2", {{"opening_PB.opening_0", "", 0.0, 0.0, 0.98, 1.02}}, 95.0},
        BundledFit{"opening_table_AT_report_valve", "valve_data2", {{"opening_AT.opening_0", "", 0.0, 0.0, 0.98, 1.02}}, 95.0},
        BundledFit{"boom_friction_system", "boom_data4",
                   {{"friction.static_force", "friction.static_force", 0.03},
                    {"friction.coulomb_force", "friction.coulomb_force", 0.03},
                    {"friction.viscous_coefficient", "friction.viscous_coefficient", 0.03},
                    {"friction.stribeck_velocity", "friction.stribeck_velocity", 0.05},
                    {"cylinder.internal_leakage", "cylinder.internal_leakage", 0.05}},
                   75.0},
        BundledFit{"actuator_system", "table_sine_10mm",
                   {{"friction.coulomb_force", "friction.coulomb_force", 0.01},
                    {"friction.viscous_coefficient", "friction.viscous_coefficient", 0.01},
                    {"cylinder.bulk_modulus", "cylinder.bulk_modulus", 0.01},
                    {"cylinder.leakage_coefficient", "cylinder.leakage_coefficient", 0.02},
                    {"valve.flow_coefficient", "valve.flow_coefficient", 0.01},
                    {"table.mass_share", "table.mass_share", 0.01},
                    {"offset.pA", "", 0.0, 0.0, 0.15e5 - 600.0, 0.15e5 + 600.0},
                    {"offset.pB", "", 0.0, 0.0, -0.1e5 - 600.0, -0.1e5 + 600.0}},
                   95.0}),
    [](const ::testing::TestParamInfo<BundledFit>& info) { return info.param.config; });

// The friction-benchmark drive (datasets/examples/drive_friction*.csv): position and voltage only;
// `hydroid fit` derives v, a, F through the sidecar (gain, filtered derivatives, decimation).
// Identifiable with separate Coulomb levels per direction are Fc+ + F0 and Fc- - F0 (a constant
// offset and an asymmetry shift the two levels alike), so the fit fixes F0 = 0 and the test compares
// those sums. 1 %: the systematic errors (zero-order hold of the voltage, half a period = 0.5 ms;
// the 30 Hz filter; the unmodelled disturbance) stay below 0.7 % in the linear IDIM-LS check of
// docs/fit.md. Relative error: an exact inverse model still leaves the disturbance d (truth file,
// rms over the record) against tau = N vir, and the 20 Hz disturbance keeps ~80 % of its rms through
// the 30 Hz filter: the figure must lie between 0.6 and 2.5 times rms(d)/rms(tau).
TEST(BundledDriveFriction, RecoversTheBenchmarkParametersThroughHydroidFitAlone) {
  const fs::path config = root() / "fits" / "drive_friction.json";
  const fs::path out = fs::temp_directory_path() / ("hydroid_bundled_drive_" + std::to_string(::getpid()) + ".json");
  const test_support::CommandRun fit = test_support::run_hydroid("fit " + config.string() + " -o " + out.string() + " --force");
  ASSERT_EQ(fit.code, 0) << fit.output;
  std::cout << fit.output;
  EXPECT_NE(fit.output.find("relative error ||tau - tau_hat|| / ||tau||"), std::string::npos) << "not printed";
  const ParameterSet fitted = read_parameter_set(out.string());
  fs::remove(out);
  std::ifstream truth_file(root() / "datasets/truth/drive_friction.truth.json");
  const nlohmann::json truth = nlohmann::json::parse(truth_file);
  const double offset = truth["force_offset"];
  const std::vector<std::pair<std::string, double>> expected{
      {"load.moving_mass", truth["moving_mass"]},
      {"friction.viscous_coefficient_positive", truth["viscous_coefficient"]},
      {"friction.viscous_coefficient_negative", truth["viscous_coefficient"]},
      {"friction.coulomb_force_positive", truth["coulomb_force_positive"].get<double>() + offset},
      {"friction.coulomb_force_negative", truth["coulomb_force_negative"].get<double>() - offset}};
  for (const auto& [name, value] : expected) {
    const Parameter* p = fitted.find(name);
    ASSERT_NE(p, nullptr) << name;
    std::printf("%-30s %10.4f  truth %10.4f  (%+.3f %%)\n", name.c_str(), p->value, value, 100.0 * (p->value / value - 1.0));
    EXPECT_NEAR(p->value, value, 0.01 * std::abs(value)) << name;
  }
  // The data-driven smoothing width is reported with the options.
  ASSERT_TRUE(fitted.fit_quality.contains("options"));
  EXPECT_EQ(fitted.fit_quality["options"]["regularisation_velocity_source"], "data");
  EXPECT_GT(fitted.fit_quality["options"]["regularisation_velocity"].get<double>(), 0.0);
  for (const char* part : {"estimation", "validation"}) {
    ASSERT_EQ(fitted.fit_quality[part].size(), 1u) << part;
    const nlohmann::json& row = fitted.fit_quality[part][0];
    ASSERT_TRUE(row.contains("relative_error")) << row.dump();
    const std::string record = fs::path(row["experiment"].get<std::string>()).stem().string();
    const nlohmann::json& stats = truth["records"][record];
    const double floor = stats["disturbance_rms"].get<double>() / stats["force_rms"].get<double>();
    const double relative = row["relative_error"]["value"];
    std::printf("%s: relative error %.3f %% (disturbance alone %.3f %%)\n", part, 100.0 * relative, 100.0 * floor);
    EXPECT_GT(relative, 0.6 * floor) << part;
    EXPECT_LT(relative, 2.5 * floor) << part;
  }
  const ParameterSet stored = read_parameter_set((root() / "fits" / "drive_friction.params.json").string());
  for (const auto& p : fitted.parameters)
    if (p.free) EXPECT_NEAR(stored.value(p.name), p.value, 1e-4 * std::abs(p.value)) << p.name;
}

}  // namespace
}  // namespace hydroid
