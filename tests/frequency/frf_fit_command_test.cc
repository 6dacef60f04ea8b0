// `hydroid fit` with "model": "frequency" end to end: the bundled valve FRF configuration recovers
// the servovalve truth and reproduces its committed parameter file; configuration errors exit 2
// naming file:line:column; --report writes the Bode figure.
//
// Tolerances (truth: datasets/truth/table_valve_chirp.truth.json, read by the test, never by a fit):
//   wnv, zeta_v  2 %: the chirp amplitude 0.05 keeps the spool linear (peak spool speed ~ 50 1/s,
//                far below the 700 1/s slew limit), so what remains is H1 leakage/bias of the Hann
//                window on a swept (non-stationary) input and the 0.002 LVDT noise; the fit's own
//                1σ is ~0.1 %.
//   D            a fifth of a sample period (0.2 x 0.2 ms at 5 kHz): the delay is exact in the
//                data, and a phase slope over 3-380 Hz resolves it far better than one sample.
// Mechanical and hydraulic stages (truth: datasets/truth/table_pink.truth.json) are model-limited,
// not noise-limited: the appendix model has a massless piston and cylinder body (the data: 150 kg
// and 800 kg), a linear valve (the data: overlap, null leakage, body and manifold losses) and a
// constant supply. Hence
//   Kp           2 %: the pushrod spring sets the anti-resonance, which the massless-body model keeps.
//   Km           10 %: the body mass (800 kg) on the mount shifts the resonance the fit attributes to Km.
//   Cp           within a factor 2; Cm not checked (the paper: "not very sensitive to Cm").
//   B            5 % (1σ 1 %): the oil column is modelled as in the data.
//   Kv, Cb       effective values: Kv between half and all of the land coefficient (the body and
//                manifold losses are in series), Cb >= 0 and below 1e-7 (no cross-port bleed in the
//                data; the valve's null leakage shows up as bleed).
// Reproduction: each committed fits/frf_*.params.json equals a fresh run within 1e-4 relative
// (floating-point differences between machines).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "ident/params/parameter_set.h"
#include "tests/support/command_line.h"

namespace hydroid {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using test_support::CommandRun;
CommandRun run(const std::string& args) { return test_support::run_hydroid(args); }

fs::path root() { return fs::path(HYDROID_SOURCE_DIR); }

class FrfFitCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hydroid_frf_fit_command_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// A configuration in the temporary directory that reads the bundled chirp.
  fs::path write_config(const std::string& name, const std::string& options) const {
    const fs::path path = dir_ / name;
    std::ofstream(path) << "{\n  \"model\": \"frequency\",\n  \"options\": " << options
                        << ",\n  \"experiments\": [\"" << (root() / "datasets/table_valve_chirp.csv").string()
                        << "\"]\n}\n";
    return path;
  }

  fs::path dir_;
};

TEST_F(FrfFitCommand, BundledValveConfigurationRecoversTheServovalveTruth) {
  const fs::path out = dir_ / "valve.params.json";
  const CommandRun r = run("fit " + (root() / "fits/frf_valve_servovalve.json").string() + " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::cout << r.output;
  EXPECT_THAT(r.output, HasSubstr("linear LS"));
  EXPECT_THAT(r.output, HasSubstr("refined"));

  const ParameterSet fitted = read_parameter_set(out.string());
  const ParameterSet truth = read_parameter_set((root() / "datasets/truth/table_valve_chirp.truth.json").string());
  EXPECT_EQ(fitted.model, "frequency_valve");
  const double sample_period = 1.0 / 5000.0;
  EXPECT_NEAR(fitted.value("valve.natural_frequency"), truth.value("valve.natural_frequency"),
              0.02 * truth.value("valve.natural_frequency"));
  EXPECT_NEAR(fitted.value("valve.damping_ratio"), truth.value("valve.damping_ratio"),
              0.02 * truth.value("valve.damping_ratio"));
  EXPECT_NEAR(fitted.value("valve.delay"), truth.value("valve.delay"), 0.2 * sample_period);
  for (const auto& p : fitted.parameters) {
    EXPECT_TRUE(p.free) << p.name;
    ASSERT_TRUE(p.standard_error.has_value()) << p.name;
    EXPECT_GT(*p.standard_error, 0.0) << p.name;
  }
  ASSERT_EQ(fitted.datasets.size(), 1u);
  EXPECT_EQ(fitted.datasets[0].sha256.size(), 64u);
  // Both answers with their band errors are kept.
  for (const char* answer : {"linear", "refined"}) {
    ASSERT_TRUE(fitted.fit_quality.contains(answer)) << answer;
    const auto& e = fitted.fit_quality[answer]["error"];
    EXPECT_GT(e["lines"].get<int>(), 100) << answer;
    EXPECT_LT(e["rms_magnitude_db"].get<double>(), 0.5) << answer;
    EXPECT_LT(e["rms_phase_deg"].get<double>(), 5.0) << answer;
  }
  EXPECT_LE(fitted.fit_quality["refined"]["cost"].get<double>(), fitted.fit_quality["linear"]["cost"].get<double>());

  // The committed parameter file is what this configuration produces.
  const ParameterSet stored = read_parameter_set((root() / "fits/frf_valve_servovalve.params.json").string());
  for (const auto& p : fitted.parameters) {
    const Parameter* q = stored.find(p.name);
    ASSERT_NE(q, nullptr) << p.name;
    EXPECT_NEAR(q->value, p.value, 1e-4 * std::abs(p.value)) << p.name;
  }

  // Nothing is overwritten without --force.
  const CommandRun again = run("fit " + (root() / "fits/frf_valve_servovalve.json").string() + " -o " + out.string());
  EXPECT_EQ(again.code, 2) << again.output;
}

/// Runs fits/NAME.json into the temporary directory; checks the committed file is reproduced.
ParameterSet run_bundled(const std::string& name, const fs::path& dir) {
  const fs::path out = dir / (name + ".params.json");
  const CommandRun r = run("fit " + (root() / "fits" / (name + ".json")).string() + " -o " + out.string());
  EXPECT_EQ(r.code, 0) << r.output;
  std::cout << r.output;
  const ParameterSet fitted = read_parameter_set(out.string());
  const ParameterSet stored = read_parameter_set((root() / "fits" / (name + ".params.json")).string());
  for (const auto& p : fitted.parameters) {
    const Parameter* q = stored.find(p.name);
    EXPECT_NE(q, nullptr) << p.name;
    if (q != nullptr) {
      EXPECT_NEAR(q->value, p.value, 1e-4 * std::abs(p.value)) << name << ": " << p.name;
    }
  }
  return fitted;
}

TEST_F(FrfFitCommand, BundledMechanicalAndHydraulicStagesGiveSensibleValues) {
  const ParameterSet truth = read_parameter_set((root() / "datasets/truth/table_pink.truth.json").string());
  const ParameterSet mechanics = run_bundled("frf_mechanical_table", dir_);
  EXPECT_EQ(mechanics.model, "frequency_mechanical");
  EXPECT_NEAR(mechanics.value("pushrod.stiffness"), truth.value("pushrod.stiffness"),
              0.02 * truth.value("pushrod.stiffness"));
  EXPECT_NEAR(mechanics.value("mount.stiffness"), truth.value("mount.stiffness"), 0.10 * truth.value("mount.stiffness"));
  EXPECT_GT(mechanics.value("pushrod.damping"), 0.5 * truth.value("pushrod.damping"));
  EXPECT_LT(mechanics.value("pushrod.damping"), 2.0 * truth.value("pushrod.damping"));
  EXPECT_GE(mechanics.value("mount.damping"), 0.0);
  EXPECT_FALSE(mechanics.find("table.mass")->free);

  const ParameterSet hydraulics = run_bundled("frf_hydraulic_table", dir_);
  EXPECT_EQ(hydraulics.model, "frequency_hydraulic");
  EXPECT_NEAR(hydraulics.value("cylinder.bulk_modulus"), truth.value("cylinder.bulk_modulus"),
              0.05 * truth.value("cylinder.bulk_modulus"));
  EXPECT_GT(hydraulics.value("valve.flow_coefficient"), 0.5 * truth.value("valve.flow_coefficient"));
  EXPECT_LT(hydraulics.value("valve.flow_coefficient"), truth.value("valve.flow_coefficient"));
  EXPECT_GE(hydraulics.value("cylinder.bleed_coefficient"), 0.0);
  EXPECT_LT(hydraulics.value("cylinder.bleed_coefficient"), 1e-7);
  // V(s) and F(s) came from the committed stage files, recorded with their hashes.
  EXPECT_EQ(hydraulics.datasets.size(), 3u);
}

TEST_F(FrfFitCommand, MissingKnownValueExitsTwo) {
  const fs::path config = write_config("mass.json", R"({"stage": "mechanical", "input": "u", "output": "x"})");
  const CommandRun r = run("fit " + config.string() + " -o " + (dir_ / "p.json").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("mass.json:1:1:"));
  EXPECT_THAT(r.output, HasSubstr("needs the known value \"table.mass\""));
}

TEST_F(FrfFitCommand, UnknownStageExitsTwoNamingTheLocation) {
  const fs::path config = write_config("stage.json", R"({"stage": "valves", "input": "u", "output": "x"})");
  const CommandRun r = run("fit " + config.string() + " -o " + (dir_ / "p.json").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("stage.json:3:24: at /options/stage"));
  EXPECT_THAT(r.output, HasSubstr("did you mean \"valve\""));
  EXPECT_FALSE(fs::exists(dir_ / "p.json"));
}

TEST_F(FrfFitCommand, MissingInputSignalExitsTwoNamingTheLocation) {
  const fs::path config = write_config("signal.json", R"({"stage": "valve", "input": "w", "output": "x"})");
  const CommandRun r = run("fit " + config.string() + " -o " + (dir_ / "p.json").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("signal.json:3:42: at /options/input"));
  EXPECT_THAT(r.output, HasSubstr("signal \"w\" is not in"));
}

TEST_F(FrfFitCommand, BadBandExitsTwoNamingTheLocation) {
  const fs::path config =
      write_config("band.json", R"({"stage": "valve", "input": "u", "output": "x", "band": [400, 3]})");
  const CommandRun r = run("fit " + config.string() + " -o " + (dir_ / "p.json").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("band.json:3:"));
  EXPECT_THAT(r.output, HasSubstr("at /options/band"));
  EXPECT_THAT(r.output, HasSubstr("0 <= lower < upper"));

  // A band beyond the FRF's lines (Nyquist of the 5 kHz data: 2.5 kHz; lines to ~550 Hz at 2048).
  const fs::path empty =
      write_config("empty.json", R"({"stage": "valve", "input": "u", "output": "x", "band": [3000, 4000]})");
  const CommandRun e = run("fit " + empty.string() + " -o " + (dir_ / "p.json").string());
  EXPECT_EQ(e.code, 2) << e.output;
  EXPECT_THAT(e.output, HasSubstr("empty.json:3:"));
  EXPECT_THAT(e.output, HasSubstr("0 FRF lines lie in the band [3000, 4000] Hz"));
}

TEST_F(FrfFitCommand, FrfFileInputAndReportWithBodePlot) {
  // An FRF CSV (hydroid frf) as the experiment: read, not estimated.
  const fs::path frf = dir_ / "x_over_u.csv";
  const CommandRun est = run("frf " + (root() / "datasets/table_valve_chirp.csv").string() + " --in u --out x -o " +
                             frf.string());
  ASSERT_EQ(est.code, 0) << est.output;
  const fs::path config = dir_ / "from_frf.json";
  std::ofstream(config) << R"({"model": "frequency", "options": {"stage": "valve", "input": "u", "output": "x",
    "band": [3, 380], "minimum_coherence": 0.9}, "experiments": ["x_over_u.csv"]})";
  const fs::path report = dir_ / "report";
  const CommandRun r = run("fit " + config.string() + " --report " + report.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("read from"));
  const ParameterSet fitted = read_parameter_set((dir_ / "from_frf.params.json").string());
  EXPECT_NEAR(fitted.value("valve.natural_frequency"), 942.5, 0.02 * 942.5);

  const fs::path index = report / "index.html";
  ASSERT_TRUE(fs::exists(index));
  std::ifstream in(index);
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(html, HasSubstr("Bode plot of"));
  const std::string marker = "src=\"img/bode";
  const std::size_t at = html.find(marker);
  ASSERT_NE(at, std::string::npos) << "no Bode image in the page";
  const std::size_t start = at + 5;
  const std::string image = html.substr(start, html.find('"', start) - start);
  EXPECT_TRUE(fs::exists(report / image)) << image;
  EXPECT_GT(fs::file_size(report / image), 1000u) << image;
}

}  // namespace
}  // namespace hydroid
