// A held valve command fitted as held, and fitted as linear (issue: input hold).
//
// Data: the actuator, open loop, a pink-noise command that a 2 kHz controller holds over each
// sample (zero-order hold), made by `hydroid generate` with the adaptive Rosenbrock reference on a
// grid 10x finer than the samples (not the fit's RK4 on the sample grid), spool LVDT, chamber
// pressures and piston LVDT with their sensor noise and quantisation (datasets/README.md).
//
// 1. Declared zero_order (the sidecar generate wrote): the 5 parameters valve natural frequency,
//    damping ratio, flow coefficient, bulk modulus and leakage come back within 0.5 % with no delay
//    parameter. Their standard errors on this record are 0.005-0.2 % (printed by the fit), so 0.5 %
//    leaves room for the integrator difference (RK4 at the sample period against the reference).
// 2. The same file read as linear: without a delay the valve dynamics are biased (the spool
//    follows a command that the fit sees Ts/2 early: wn off by several %); freeing valve.delay
//    gives D = Ts/2 = 0.25 ms (within 0.05 ms = 10 % of the sample period: the delay's standard
//    error is ~1 us, the rest is the average lead of linear interpolation over a staircase, which
//    is Ts/2 only on average over the spectrum) and the five parameters back within 1 %.
// 3. hydroid diagnose on the linear reading names transport_delay with D ~ Ts/2 and says that half
//    a sample of delay is what a held input fitted as linear looks like. Candidates: the delay and
//    the other spool-timing effect it could be mistaken for (the slew limit). The whole library
//    gives the same answer (transport_delay dBIC -8.2e5, next coulomb_friction -2.6e4) but takes
//    minutes: with valve_overlap as well this test took 147 s instead of 16 s (its refit ends above
//    the baseline and is restarted; docs/diagnose.md lists it among the restarts that do not recover).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "ident/params/parameter_set.h"
#include "tests/support/command_line.h"

namespace hydroid {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using test_support::run_hydroid;

constexpr double kSamplePeriod = 1.0 / 2000.0;

const std::map<std::string, double>& truth() {
  static const std::map<std::string, double> t = {{"valve.natural_frequency", 942.5},
                                                  {"valve.damping_ratio", 0.7},
                                                  {"valve.flow_coefficient", 4.2e-6},
                                                  {"cylinder.bulk_modulus", 1.3e9},
                                                  {"cylinder.leakage_coefficient", 1.5e-11}};
  return t;
}

std::string spec(const std::string& name, int seed) {
  return R"({
  "name": ")" + name + R"(",
  "description": "actuator, pink-noise command held by a 2 kHz controller",
  "system": "actuator",
  "parameters": {"valve.natural_frequency": 942.5, "valve.damping_ratio": 0.7, "valve.flow_coefficient": 4.2e-6,
                 "cylinder.bulk_modulus": 1.3e9, "cylinder.leakage_coefficient": 1.5e-11,
                 "friction.viscous_coefficient": 3000.0},
  "effects": {"internal_leakage": true, "viscous_friction": true},
  "duration": 3.0, "sample_rate": 2000, "seed": )" + std::to_string(seed) + R"(,
  "inputs": {"u": {"type": "pink_noise", "amplitude": 0.02, "f_min": 0.5, "f_max": 400.0}},
  "hold": {"u": "zero_order"},
  "sensors": {"y": {"noise": 5e-6, "quantisation": 1e-6},
              "pA": {"noise": 3000.0, "quantisation": 2441.40625},
              "pB": {"noise": 3000.0, "quantisation": 2441.40625},
              "x": {"noise": 0.002, "quantisation": 0.000244140625}},
  "outputs": ["y", "pA", "pB", "x"],
  "simulation": {"integrator": "rosenbrock", "tolerance": 1e-8, "oversampling": 10}
})";
}

class HeldCommandFit : public ::testing::Test {
 protected:
  static fs::path dir() {
    static const fs::path d = fs::temp_directory_path() / ("hydroid_hold_fit_" + std::to_string(::getpid()));
    return d;
  }
  static void SetUpTestSuite() {
    fs::create_directories(dir());
    for (const auto& [name, seed] : {std::pair<std::string, int>{"held_est", 41}, {"held_val", 42}}) {
      const fs::path s = dir() / (name + ".spec.json");
      std::ofstream(s) << spec(name, seed);
      const auto run = run_hydroid("generate " + s.string() + " -o " + dir().string() + " --force");
      ASSERT_EQ(run.code, 0) << run.output;
    }
  }
  static void TearDownTestSuite() { fs::remove_all(dir()); }

  /// A system-fit configuration on the two records; `hold` "" keeps the sidecar's.
  static std::string config(const std::string& hold, bool delay_free, const std::string& effects_extra = "") {
    auto experiment = [&](const std::string& name) {
      const std::string path = (dir() / (name + ".csv")).string();
      if (hold.empty()) return "\"" + path + "\"";
      return "{\"path\": \"" + path + "\", \"hold\": {\"u\": \"" + hold + "\"}}";
    };
    std::string free = R"(
    "valve.natural_frequency": {"start": 850},
    "valve.damping_ratio": {"start": 0.8},
    "valve.flow_coefficient": {"start": 3.8e-6},
    "cylinder.bulk_modulus": {"start": 1.1e9},
    "cylinder.leakage_coefficient": {"start": 1.0e-11})";
    if (delay_free) free += R"(,
    "valve.delay": {"start": 1e-4, "lower": 0, "upper": 2e-3})";
    return R"({
  "model": "system",
  "options": {"system": "actuator", "effects": ["internal_leakage", "viscous_friction")" +
           std::string(delay_free ? ", \"transport_delay\"" : "") + effects_extra + R"(]},
  "start": ")" + (fs::path(HYDROID_SOURCE_DIR) / "datasets/nominal/actuator.json").string() + R"(",
  "experiments": [)" + experiment("held_est") + R"(],
  "validation": [)" + experiment("held_val") + R"(],
  "free": {)" + free + R"(
  },
  "fixed": {"friction.viscous_coefficient": 3000.0},
  "signals": {"y": {}, "pA": {}, "pB": {}, "x": {}},
  "solver": {"max_iterations": 60}
})";
  }

  /// Runs `hydroid fit` on `text`; returns the fitted parameter file.
  static ParameterSet fit(const std::string& name, const std::string& text) {
    const fs::path c = dir() / (name + ".json");
    std::ofstream(c) << text;
    const fs::path out = dir() / (name + ".params.json");
    const auto run = run_hydroid("fit " + c.string() + " -o " + out.string() + " --force");
    EXPECT_EQ(run.code, 0) << run.output;
    return read_parameter_set(out.string());
  }
};

/// Prints each parameter's value and error against the truth (the figures README quotes).
void print_errors(const std::string& what, const ParameterSet& set) {
  std::printf("%s:", what.c_str());
  for (const auto& [name, value] : truth()) {
    if (const Parameter* p = set.find(name)) std::printf(" %s %+.3f %%", name.c_str(), 100.0 * (p->value - value) / value);
  }
  if (set.effects.count("transport_delay") && set.effects.at("transport_delay")) {
    if (const Parameter* d = set.find("valve.delay")) std::printf(" valve.delay %.4g ms", d->value * 1e3);
  }
  std::printf("\n");
}

double relative_error(const ParameterSet& set, const std::string& name) {
  const Parameter* p = set.find(name);
  if (p == nullptr) return INFINITY;
  return (p->value - truth().at(name)) / truth().at(name);
}

TEST_F(HeldCommandFit, DeclaredZeroOrderRecoversTheFiveParametersWithoutADelay) {
  const ParameterSet set = fit("zoh", config("", false));
  print_errors("zero_order", set);
  for (const auto& [name, value] : truth()) {
    EXPECT_LT(std::abs(relative_error(set, name)), 0.005) << name << " = " << set.find(name)->value << ", truth " << value;
  }
}

TEST_F(HeldCommandFit, ReadAsLinearTheValveLooksHalfASampleLate) {
  // Without a delay parameter the linear reading biases the spool dynamics.
  const ParameterSet biased = fit("linear_nodelay", config("linear", false));
  print_errors("linear, no delay", biased);
  EXPECT_GT(std::abs(relative_error(biased, "valve.natural_frequency")), 0.02)
      << "wn " << biased.find("valve.natural_frequency")->value;
  // With the delay free, D = Ts/2 and the rest recovers.
  const ParameterSet set = fit("linear_delay", config("linear", true));
  print_errors("linear, delay free", set);
  ASSERT_NE(set.find("valve.delay"), nullptr);
  EXPECT_NEAR(set.find("valve.delay")->value, 0.5 * kSamplePeriod, 0.1 * kSamplePeriod);
  for (const auto& [name, value] : truth()) {
    EXPECT_LT(std::abs(relative_error(set, name)), 0.01) << name << " = " << set.find(name)->value << ", truth " << value;
  }
}

TEST_F(HeldCommandFit, DiagnoseNamesTheHalfSampleDelayOfALinearReading) {
  const fs::path c = dir() / "diagnose.json";
  std::ofstream(c) << config("linear", false);
  const fs::path json = dir() / "diagnose.report.json";
  const auto run = run_hydroid("diagnose " + c.string() + " -o " + (dir() / "diagnose.params.json").string() +
                               " --json " + json.string() +
                               " --force --quiet --max-effects 1 --candidates transport_delay,slew_rate_limit");
  ASSERT_EQ(run.code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("verdict: missing: transport_delay"));
  EXPECT_THAT(run.output, HasSubstr("half a sample of delay is what a command held by its controller"));
  const ParameterSet extended = read_parameter_set((dir() / "diagnose.params.json").string());
  ASSERT_NE(extended.find("valve.delay"), nullptr);
  EXPECT_NEAR(extended.find("valve.delay")->value, 0.5 * kSamplePeriod, 0.1 * kSamplePeriod);
}

}  // namespace
}  // namespace hydroid
