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
                   {{"nominal_flow_PA", "valve.nominal_flow_PA", 0.006},
                    {"nominal_flow_PB", "valve.nominal_flow_PB", 0.006},
                    {"nominal_flow_AT", "valve.nominal_flow_AT", 0.006},
                    {"nominal_flow_BT", "valve.nominal_flow_BT", 0.006}},
                   95.0},
        BundledFit{"valve_dynamics_report_valve", "valve_data3",
                   {{"valve_natural_frequency", "valve.natural_frequency", 0.01},
                    {"valve_damping_ratio", "valve.damping_ratio", 0.01},
                    {"valve_delay", "valve.delay", 0.0, 0.5e-3 + 0.1e-3}},
                   95.0},
        BundledFit{"valve_dynamics_servovalve", "table_valve_step",
                   {{"valve_natural_frequency", "valve.natural_frequency", 0.01},
                    {"valve_damping_ratio", "valve.damping_ratio", 0.01},
                    {"valve_delay", "valve.delay", 0.0, 0.05e-3 + 0.1e-3}},
                   90.0},
        BundledFit{"chamber_pressure_boom", "boom_data4",
                   {{"internal_leakage", "cylinder.internal_leakage", 0.05},
                    {"bulk_modulus", "", 0.0, 0.0, 0.7e9, 1.4e9}},
                   70.0},
        BundledFit{"opening_table_PA_report_valve", "valve_data1", {{"opening_7", "", 0.0, 0.0, 0.98, 1.02}}, 95.0},
        BundledFit{"opening_table_BT_report_valve", "valve_data1", {{"opening_7", "", 0.0, 0.0, 0.98, 1.02}}, 95.0},
        BundledFit{"opening_table_PB_report_valve", "valve_data2", {{"opening_0", "", 0.0, 0.0, 0.98, 1.02}}, 95.0},
        BundledFit{"opening_table_AT_report_valve", "valve_data2", {{"opening_0", "", 0.0, 0.0, 0.98, 1.02}}, 95.0},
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

}  // namespace
}  // namespace hydroid
