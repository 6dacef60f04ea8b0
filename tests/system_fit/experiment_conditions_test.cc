// Per-experiment mode, constant inputs and initial state (issue 14 item 5): one boom rig, a
// closed-loop staircase test (theta_ref) and an open-loop pulse test (u), fitted together from
// files through a `hydroid fit` configuration whose experiment entries say "mode",
// "constant_inputs" and "initial_state"; a configuration with only the global mode cannot take
// both; single and multiple shooting honour a stated initial state; a diagnosis of both records
// names a hidden effect. Data from the Rosenbrock reference (fit_data.h) with seeded noise.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "ident/data/csv_writer.h"
#include "ident/diagnosis/diagnose.h"
#include "ident/system_fit/system_fitter.h"
#include "models/systems/boom.h"
#include "tests/testing/fit_data.h"
#include "tests/testing/synthetic_case.h"

namespace hydroid::system_fit {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr double kRate = 250.0;     // [Hz]
constexpr double kDuration = 3.0;   // [s]
constexpr double kDegree = M_PI / 180.0;
constexpr double kSupply = 2.0e7;   // [Pa] pS: 200 bar
constexpr double kTank = 2.0e5;     // [Pa] pT: 2 bar
const std::map<std::string, double> kNoise{{"y", 2e-5}, {"pA", 5e3}, {"pB", 5e3}};  // the boom's sensors

/// Truth: table defaults with the P->A / P->B nominal flows and the controller gain off the start.
std::vector<double> truth_parameters(const std::map<std::string, double>& more = {}) {
  const SystemDeclaration& d = BoomSystem::declaration();
  std::vector<double> p;
  for (const auto& row : d.parameters) p.push_back(row.default_value);
  p[d.parameter_index("valve.nominal_flow_PA")] = 7.0e-4;
  p[d.parameter_index("valve.nominal_flow_PB")] = 6.4e-4;
  p[d.parameter_index("controller.proportional_gain")] = -9.0;
  for (const auto& [name, value] : more) p[d.parameter_index(name)] = value;
  return p;
}

/// Raised-cosine step from 0 to 1 over `rise` starting at t = 0 (C^1: resolved by the samples).
double ramp(double t, double rise) {
  if (t <= 0.0) return 0.0;
  if (t >= rise) return 1.0;
  return 0.5 * (1.0 - std::cos(M_PI * t / rise));
}

/// theta_ref: -50 deg, then steps of `steps` [deg] every 0.8 s from 0.4 s, 0.08 s edges.
std::vector<double> staircase(const std::vector<double>& t, const std::vector<double>& steps) {
  std::vector<double> out;
  for (double s : t) {
    double deg = -50.0;
    for (std::size_t k = 0; k < steps.size(); ++k) deg += steps[k] * ramp(s - 0.4 - 0.8 * k, 0.08);
    out.push_back(deg * kDegree);
  }
  return out;
}

/// u: pulses of `heights` lasting 0.3 s every 0.7 s from 0.3 s, 0.06 s edges, 0 between.
std::vector<double> pulses(const std::vector<double>& t, const std::vector<double>& heights) {
  std::vector<double> out;
  for (double s : t) {
    double u = 0.0;
    for (std::size_t k = 0; k < heights.size(); ++k) {
      const double start = 0.3 + 0.7 * k;
      u += heights[k] * (ramp(s - start, 0.06) - ramp(s - start - 0.3, 0.06));
    }
    out.push_back(u);
  }
  return out;
}

/// A closed-loop staircase record (theta_ref; pS, pT not recorded: the regulated supply).
Experiment staircase_record(const BoomSystem& truth_system, const std::vector<double>& truth,
                            const std::vector<double>& steps, unsigned seed, const std::string& label) {
  testing::SyntheticSpec spec;
  spec.label = label;
  spec.time = testing::uniform_time(kDuration, kRate);
  spec.inputs["theta_ref"] = staircase(spec.time, steps);
  spec.inputs["pS"] = {kSupply};
  spec.inputs["pT"] = {kTank};
  spec.outputs = {"y", "pA", "pB"};
  spec.noise = kNoise;
  spec.seed = seed;
  return testing::make_synthetic(truth_system, truth, spec);
}

/// An open-loop pulse record (u, and pS, pT recorded as constant columns), from the consistent
/// initial state with `initial_state` over it.
Experiment pulse_record(const BoomSystem& truth_system, const std::vector<double>& truth,
                        const std::vector<double>& heights, unsigned seed, const std::string& label,
                        const std::map<std::string, double>& initial_state = {}) {
  testing::SyntheticSpec spec;
  spec.label = label;
  spec.time = testing::uniform_time(kDuration, kRate);
  spec.inputs["u"] = pulses(spec.time, heights);
  spec.inputs["pS"] = std::vector<double>(spec.time.size(), kSupply);
  spec.inputs["pT"] = std::vector<double>(spec.time.size(), kTank);
  spec.outputs = {"y", "pA", "pB"};
  spec.noise = kNoise;
  spec.seed = seed;
  spec.initial_state = initial_state;
  return testing::make_synthetic(truth_system, truth, spec);
}

constexpr double kPulseOmega = 0.03;  // [rad/s] the pulse record's stated initial joint rate

/// The entries' keys of the pair: the staircase in closed loop on a regulated 200-bar supply, the
/// pulse test in open loop starting at omega = kPulseOmega.
const char* const kStaircaseKeys = R"(, "mode": "closed_loop", "constant_inputs": {"pS": [200, "bar"], "pT": [2, "bar"]})";
const char* const kPulseKeys = R"(, "mode": "open_loop", "initial_state": {"omega": 0.03})";

class PerExperimentConditions : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hydroid_experiment_conditions_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const std::vector<double> truth = truth_parameters();
    // The contract CSV writer: every value reads back to the identical double.
    write_csv((dir_ / "staircase.csv").string(),
              staircase_record(BoomSystem(EffectSet{}, "closed_loop"), truth, {3.0, 3.0, -4.0}, 11, "staircase"));
    write_csv((dir_ / "pulse.csv").string(), pulse_record(BoomSystem(EffectSet{}, "open_loop"), truth,
                                                          {0.25, -0.25, 0.35, -0.35}, 12, "pulse", {{"omega", kPulseOmega}}));
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// A boom fit configuration over both records; `options` and the two entries' extra keys given.
  std::string write_config(const std::string& options, const std::string& staircase_keys,
                           const std::string& pulse_keys, const std::string& name = "fit.json") {
    const std::string text = R"({
  "model": "system",
  "options": )" + options + R"(,
  "experiments": [
    {"path": "staircase.csv", "hold": {"theta_ref": "linear"})" + staircase_keys + R"(},
    {"path": "pulse.csv", "hold": {"u": "linear"})" + pulse_keys + R"(}
  ],
  "free": {
    "valve.nominal_flow_PA": {"start": 6.667e-4, "lower": 3e-4, "upper": 1.5e-3},
    "valve.nominal_flow_PB": {"start": 6.667e-4, "lower": 3e-4, "upper": 1.5e-3},
    "controller.proportional_gain": {"start": -8.036, "lower": -20, "upper": -2}
  },
  "signals": {"y": {"sigma": 2e-5}, "pA": {"sigma": 5e3}, "pB": {"sigma": 5e3}},
  "solver": {"max_iterations": 40}
})";
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }

  fs::path dir_;
};

/// |estimate - truth| < 4 standard errors for the three free parameters (the standard errors from
/// ceres::Covariance scaled by the residual variance), and the data fitted to the noise floor.
void expect_recovered(const SystemFitOutcome& out) {
  ASSERT_TRUE(out.result.success) << out.result.message;
  const std::vector<double> truth = truth_parameters();
  const SystemDeclaration& d = BoomSystem::declaration();
  for (std::size_t b = 0; b < out.result.free_names.size(); ++b) {
    const std::string& name = out.result.free_names[b];
    const double v = out.result.estimate[d.parameter_index(name)];
    const double t = truth[d.parameter_index(name)];
    ASSERT_TRUE(out.result.standard_error[b].has_value()) << name;
    const double se = *out.result.standard_error[b];
    std::cout << name << ": " << v << " (truth " << t << ", se " << se << ", " << (v - t) / se << " se)\n";
    EXPECT_LT(std::abs(v - t), 4.0 * se) << name;
    EXPECT_LT(se, 0.01 * std::abs(t)) << name << ": the records determine it to better than 1 %";
  }
  EXPECT_NEAR(out.result.residual_variance, 1.0, 0.15);  // white noise of the stated sigmas
}

TEST_F(PerExperimentConditions, ClosedLoopStaircaseAndOpenLoopPulseFitTogether) {
  const std::string config = write_config(R"({"system": "boom", "method": "single_shooting"})", kStaircaseKeys, kPulseKeys);
  const SystemFitSetup setup = setup_from_config(fit::read_fit_config(config));
  ASSERT_EQ(setup.estimation.size(), 2u);
  EXPECT_EQ(setup.estimation[0].conditions.mode, "closed_loop");
  EXPECT_EQ(setup.estimation[0].conditions.constant_inputs.at("pS").value, kSupply);  // 200 bar
  EXPECT_EQ(setup.estimation[0].conditions.constant_inputs.at("pS").si_unit, "Pa");
  EXPECT_EQ(setup.estimation[1].conditions.initial_state.at("omega").value, kPulseOmega);
  const SystemFitOutcome out = run_system_fit(setup);
  std::cout << format_system_fit_summary(out);
  expect_recovered(out);
  // Each record was simulated in its own mode (the model's instance of it), the gain read from the
  // closed loop only.
  const auto* model = dynamic_cast<const SystemFitModel<BoomSystem>*>(out.job.model.get());
  ASSERT_NE(model, nullptr);
  EXPECT_EQ(model->prepare(setup.estimation[0], out.job.signals).mode.name, "closed_loop");
  EXPECT_EQ(model->prepare(setup.estimation[1], out.job.signals).mode.name, "open_loop");
  EXPECT_TRUE(model->system("closed_loop").closed_loop());
  EXPECT_FALSE(model->system("open_loop").closed_loop());
  // The parameter file keeps the entries' keys (fit_configuration).
  const ParameterSet set = to_parameter_set(out);
  EXPECT_EQ(set.fit_configuration["experiments"][0]["mode"], "closed_loop");
  EXPECT_EQ(set.fit_configuration["experiments"][1]["initial_state"]["omega"], kPulseOmega);
}

TEST_F(PerExperimentConditions, MultipleShootingHonoursTheStatedInitialState) {
  // The pulse record starts moving (omega = 0.03 rad/s): its first segment must start there too.
  const std::string config = write_config(
      R"({"system": "boom", "method": "multiple_shooting", "segment_duration": 0.75})", kStaircaseKeys, kPulseKeys);
  const SystemFitOutcome out = run_system_fit(setup_from_config(fit::read_fit_config(config)));
  std::cout << format_system_fit_summary(out);
  EXPECT_EQ(out.report.method, Method::kMultipleShooting);
  EXPECT_GE(out.report.segments, 8);
  expect_recovered(out);
}

TEST_F(PerExperimentConditions, AtRestCannotFitARecordThatStartsMoving) {
  // The same configuration with the pulse record "at_rest": its first oscillation is unexplained.
  const std::string stated = write_config(R"({"system": "boom"})", kStaircaseKeys, kPulseKeys, "stated.json");
  const std::string at_rest = write_config(R"({"system": "boom"})", kStaircaseKeys,
                                           R"(, "mode": "open_loop", "initial_state": "at_rest")", "at_rest.json");
  const SystemFitOutcome good = run_system_fit(setup_from_config(fit::read_fit_config(stated)));
  const SystemFitOutcome bad = run_system_fit(setup_from_config(fit::read_fit_config(at_rest)));
  ASSERT_TRUE(good.result.success);
  std::cout << "residual variance: stated initial state " << good.result.residual_variance << ", at rest "
            << bad.result.residual_variance << "\n";
  EXPECT_LT(good.result.residual_variance, 1.15);
  EXPECT_GT(bad.result.residual_variance, 3.0 * good.result.residual_variance);
}

/// The InputError of fitting `config`, or "" if none.
std::string error_of(const std::string& config) {
  try {
    run_system_fit(setup_from_config(fit::read_fit_config(config)));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(PerExperimentConditions, AGlobalModeCannotTakeBothRecords) {
  // Only the global "mode": closed loop reads theta_ref, which the pulse record lacks; open loop
  // reads u, which the staircase lacks. Either way the error names the record, the input and the entry.
  const std::string closed = write_config(R"({"system": "boom", "mode": "closed_loop", "inputs": {"pS": 2e7, "pT": 2e5}})",
                                          "", "", "closed.json");
  std::string message = error_of(closed);
  EXPECT_THAT(message, HasSubstr(closed));
  EXPECT_THAT(message, HasSubstr("at /experiments/1: "));
  EXPECT_THAT(message, HasSubstr("pulse.csv lacks input theta_ref"));
  EXPECT_THAT(message, HasSubstr("give the experiment its mode (\"mode\")"));  // the way out
  message = error_of(write_config(R"({"system": "boom", "mode": "open_loop", "inputs": {"pS": 2e7, "pT": 2e5}})", "",
                                  "", "open.json"));
  EXPECT_THAT(message, HasSubstr("at /experiments/0: "));
  EXPECT_THAT(message, HasSubstr("staircase.csv lacks input u"));
}

/// "file:LINE:" of the first line of `path` containing `needle`.
std::string line_of(const std::string& path, const std::string& needle) {
  std::ifstream in(path);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find(needle) != std::string::npos) return path + ":" + std::to_string(n) + ":";
  return "(not found)";
}

/// A configuration error of the entries' keys: what the two entries say, the text on the line the
/// error must point at, its JSON pointer and what the message must say.
struct EntryError {
  std::string label;
  std::string staircase_keys, pulse_keys;
  std::string needle, pointer, message;
};

void PrintTo(const EntryError& c, std::ostream* out) { *out << c.label; }

class LocatedEntryError : public PerExperimentConditions, public ::testing::WithParamInterface<EntryError> {};

TEST_P(LocatedEntryError, NamesFileLineKeyAndWhatIsWrong) {
  const EntryError& c = GetParam();
  const std::string config = write_config(R"({"system": "boom"})", c.staircase_keys, c.pulse_keys, c.label + ".json");
  const std::string message = error_of(config);
  EXPECT_THAT(message, HasSubstr(line_of(config, c.needle)));
  EXPECT_THAT(message, HasSubstr("at " + c.pointer + ": "));
  EXPECT_THAT(message, HasSubstr(c.message));
}

const char* const kOpen = R"(, "mode": "open_loop")";
const char* const kClosed = R"(, "mode": "closed_loop")";

INSTANTIATE_TEST_SUITE_P(
    Cases, LocatedEntryError,
    ::testing::Values(
        EntryError{"unknown_state", kStaircaseKeys, std::string(kOpen) + R"(, "initial_state": {"thetta": [-45, "deg"]})",
                   "thetta", "/experiments/1/initial_state/thetta",
                   "no state \"thetta\" (did you mean \"theta\"?); its states: x, valve.v, pA, pB, theta, omega"},
        EntryError{"bad_mode", R"(, "mode": "closed_lop")", kOpen, "closed_lop", "/experiments/0/mode",
                   "no mode \"closed_lop\" (did you mean \"closed_loop\"?); modes: open_loop, closed_loop"},
        EntryError{"wrong_dimension", std::string(kClosed) + R"(, "constant_inputs": {"pS": [200, "mm"], "pT": 2e5})",
                   kOpen, "mm", "/experiments/0/constant_inputs/pS", "input pS is in Pa; the unit given converts to m"},
        EntryError{"unread_input", std::string(kClosed) + R"(, "constant_inputs": {"u": 0, "pS": 2e7, "pT": 2e5})",
                   kOpen, "\"u\": 0", "/experiments/0/constant_inputs/u", "input u is not read in mode closed_loop"},
        EntryError{"misspelt_input", std::string(kClosed) + R"(, "constant_inputs": {"pSup": 2e7, "pT": 2e5})", kOpen,
                   "pSup", "/experiments/0/constant_inputs/pSup", "no input \"pSup\" (did you mean \"pS\"?)"},
        EntryError{"initial_state_shape", std::string(kClosed) + R"(, "initial_state": "moving")", kOpen, "moving",
                   "/experiments/0/initial_state", "expected \"at_rest\""},
        EntryError{"unknown_unit", std::string(kClosed) + R"(, "constant_inputs": {"pS": [200, "barr"]})", kOpen,
                   "barr", "/experiments/0/constant_inputs/pS/1", "unknown unit \"barr\""}),
    [](const ::testing::TestParamInfo<EntryError>& info) { return info.param.label; });

TEST_F(PerExperimentConditions, OnlyWholeSystemFitsReadTheKeys) {
  const fs::path other = dir_ / "friction.json";
  std::ofstream(other) << R"({"model": "friction_force_balance", "experiments": [{"path": "pulse.csv", "mode": "open_loop"}]})";
  const std::string message = error_of(other.string());
  EXPECT_THAT(message, HasSubstr("at /experiments/0/mode: "));
  EXPECT_THAT(message, HasSubstr("read by whole-system fits (\"model\": \"system\") only"));
}

TEST(ExperimentConditionsDiagnosis, HiddenFrictionNamedFromClosedAndOpenLoopRecordsTogether) {
  // Coulomb friction hidden in both records (and in two validation records with other steps and
  // pulses); the baseline without it fits the two nominal flows. 3 s at 250 Hz each.
  const double coulomb = 6000.0;  // [N]
  const std::vector<double> truth = truth_parameters({{"friction.coulomb_force", coulomb}});
  const BoomSystem closed(EffectSet{Effect::coulomb_friction}, "closed_loop");
  const BoomSystem open(EffectSet{Effect::coulomb_friction}, "open_loop");
  auto closed_loop = [](Experiment e) {
    e.conditions.mode = "closed_loop";
    e.conditions.constant_inputs = {{"pS", {kSupply, "Pa"}}, {"pT", {kTank, "Pa"}}};
    return e;
  };
  auto open_loop = [](Experiment e) {
    e.conditions.mode = "open_loop";
    return e;
  };
  SystemFitSetup setup;
  setup.options.system = "boom";
  setup.estimation = {closed_loop(staircase_record(closed, truth, {3.0, 3.0, -4.0}, 21, "staircase")),
                      open_loop(pulse_record(open, truth, {0.25, -0.25, 0.35, -0.35}, 22, "pulse"))};
  setup.validation = {closed_loop(staircase_record(closed, truth, {-3.0, 4.0, 2.0}, 23, "staircase 2")),
                      open_loop(pulse_record(open, truth, {-0.3, 0.3, -0.2, 0.2}, 24, "pulse 2"))};
  for (const char* flow : {"valve.nominal_flow_PA", "valve.nominal_flow_PB"})
    setup.parameters.push_back(diagnosis::testing::free_parameter(flow, 6.667e-4, 3e-4, 1.5e-3));
  fit::ParameterSpec gain;  // known: the controller's setting
  gain.name = "controller.proportional_gain";
  gain.start = truth[BoomSystem::declaration().parameter_index(gain.name)];
  setup.parameters.push_back(gain);
  for (const auto& [name, sigma] : kNoise) setup.signals.push_back(signal_spec(name, sigma));
  setup.solver.max_iterations = 40;

  diagnosis::DiagnoseOptions o;
  o.threads = 2;
  o.max_accepted = 1;
  o.progress = &std::cout;
  const diagnosis::DiagnosisResult r = diagnosis::diagnose(setup, o);
  std::cout << diagnosis::format_summary(r);
  ASSERT_FALSE(r.rounds.empty());
  ASSERT_FALSE(r.rounds.front().candidates.empty());
  const diagnosis::CandidateResult& top = r.rounds.front().candidates.front();
  EXPECT_EQ(std::string(effect_name(top.effect)), "coulomb_friction");
  EXPECT_TRUE(top.significant) << top.reason;
  ASSERT_EQ(r.accepted.size(), 1u);
  EXPECT_EQ(r.accepted.front(), Effect::coulomb_friction);
  EXPECT_EQ(r.verdict, "missing: coulomb_friction");
  // The data's inputs are the fit's samples (fit_data.h), so the integrators agree to well below
  // the noise: the force within 4 standard errors, the validation records at the noise floor.
  const std::optional<double> se = r.final_model.error("friction.coulomb_force");
  ASSERT_TRUE(se.has_value());
  EXPECT_NEAR(r.final_model.value("friction.coulomb_force"), coulomb, 4.0 * *se);
  EXPECT_LT(*se, 0.01 * coulomb);
  EXPECT_LT(r.final_model.validation_mean_square, o.noise_floor_factor);
}

}  // namespace
}  // namespace hydroid::system_fit
