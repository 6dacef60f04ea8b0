// The registry, simulate_experiment and `generate` on a toy system registered from this test
// (the real systems register from ident/systems/). Signals, sensors, reproducibility (same seed,
// same bytes), truth file, and the located error messages of bad specs.

#include <gmock/gmock.h>
#include <sys/wait.h>
#include <unistd.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "ident/core/input_error.h"
#include "ident/core/run_failure.h"
#include "ident/data/experiment.h"
#include "ident/generate/generate_spec.h"
#include "ident/generate/random.h"
#include "ident/generate/sensor.h"
#include "ident/generate/signals.h"
#include "ident/io/sha256.h"
#include "ident/params/parameter_set.h"
#include "ident/simulation/simulate_experiment.h"
#include "ident/simulation/system_adapter.h"
#include "models/system/rk4.h"
#include "tests/simulation/toy_systems.h"

HYDROID_REGISTER_SYSTEM(oscillator, hydroid::testing::Oscillator, "mass-spring-damper (test toy)")

namespace hydroid {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;
using testing::Oscillator;

namespace fs = std::filesystem;

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("hydroid_sim_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<double> grid(double t_end, double dt) {
  std::vector<double> t;
  for (int k = 0; k <= static_cast<int>(std::lround(t_end / dt)); ++k) t.push_back(k * dt);
  return t;
}

// ---------------------------------------------------------------------------------------------
// Registry and simulate_experiment

TEST(Registry, FindsTheToyAndNamesTheRegisteredSystemsForAnUnknownOne) {
  ASSERT_NE(find_system("oscillator"), nullptr);
  EXPECT_EQ(find_system("oscillator")->declaration().name, "oscillator");
  EXPECT_THAT(registered_system_names(), HasSubstr("oscillator"));
  try {
    require_system("oscilator", {"p.json", 2, 12});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("p.json:2:12: unknown system 'oscilator'; registered systems: "));
    EXPECT_THAT(e.what(), HasSubstr("oscillator"));
  }
  EXPECT_THROW(find_system("oscillator")->create(EffectSet{Effect::coulomb_friction}, "", {}), InputError);
  EXPECT_THROW(find_system("oscillator")->create(EffectSet{}, "closed_loop", {}), InputError);
  EXPECT_EQ(integrator_from_name("rosenbrock"), Integrator::rosenbrock);
  EXPECT_THROW(integrator_from_name("euler"), InputError);
}

TEST(SimulateExperiment, ParameterSetAndExperimentGiveTheSameTrajectoryAsTheTemplate) {
  ParameterSet set = make_parameter_set("oscillator", Oscillator::declaration().parameters.data(),
                                        Oscillator::declaration().parameters.size());
  set.set("load.damping", 80.0, "N s/m");
  set.set("input.delay", 3e-3, "s");
  set.effects["transport_delay"] = true;
  const std::unique_ptr<SimulatedSystem> system = system_for(set, "");
  ASSERT_TRUE(system->effects().has(Effect::transport_delay));
  const std::vector<double> params = flat_parameters(system->declaration(), set, false);
  EXPECT_DOUBLE_EQ(params[Oscillator::kDamping], 80.0);

  Experiment input;
  input.path = "in.csv";
  input.time = grid(2.0, 1e-3);
  Signal force;
  force.name = "F";
  for (double t : input.time) force.values.push_back(t < 0.1 ? 0.0 : 50.0);
  input.signals.push_back(force);
  SimulationOptions options;
  const SimulationResult result = simulate_experiment(*system, params, input, options);
  ASSERT_TRUE(result.report.status.ok) << result.report.status.message;
  EXPECT_TRUE(result.report.automatic_step);
  EXPECT_EQ(result.report.substeps, 1);  // |lambda| = 31.6 1/s: h_stable = 63 ms > 1 ms
  ASSERT_EQ(result.experiment.signals.size(), 3u);
  EXPECT_EQ(result.experiment.signals[0].name, "y");

  InputTable table({"F"}, input.time, {force.values});
  ASSERT_EQ(table.Finalize(), "");
  Trajectory<double> direct;
  ASSERT_TRUE(simulate_rk4(Oscillator(EffectSet{Effect::transport_delay}), params.data(), InputSource<double>(table),
                           input.time, {}, &direct)
                  .ok);
  for (std::size_t k = 0; k < input.time.size(); ++k) {
    EXPECT_DOUBLE_EQ(result.experiment.signals[0].values[k], direct.output(k, 0));
  }
  // Static deflection 50 N / 1e4 N/m = 5 mm; the transient decays at zeta w = 4 1/s, to
  // 5 mm x e^(-4 x 1.9) = 2.5 um by t = 2 s.
  EXPECT_NEAR(result.experiment.signals[0].values.back(), 5e-3, 1e-5);

  options.integrator = Integrator::rosenbrock;
  const SimulationResult reference = simulate_experiment(*system, params, input, options);
  ASSERT_TRUE(reference.report.status.ok);
  // The input has a kink every sample (linear interpolation), RK4 at 1 step per sample is 4th
  // order on each piece: (w h)^4 / 120 ~ 1e-8 relative per unit w t; 1e-7 m of 5 mm is ample.
  for (std::size_t k = 0; k < input.time.size(); ++k) {
    EXPECT_NEAR(reference.experiment.signals[0].values[k], direct.output(k, 0), 1e-7);
  }
}

TEST(SimulateExperiment, FileErrorsNameTheProblem) {
  ParameterSet set = make_parameter_set("oscillator", Oscillator::declaration().parameters.data(),
                                        Oscillator::declaration().parameters.size());
  set.source_path = "boom.json";
  set.effects["coulomb"] = true;
  EXPECT_THAT([&] { system_for(set, ""); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("unknown effect 'coulomb'; effects are: transport_delay")));
  set.effects.clear();
  set.effects["coulomb_friction"] = true;
  EXPECT_THAT([&] { system_for(set, ""); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("does not support effect(s) coulomb_friction")));
  set.effects.clear();
  set.parameters.erase(set.parameters.begin() + 1);
  EXPECT_THAT([&] { flat_parameters(Oscillator::declaration(), set, false); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("needs parameter(s) load.stiffness")));
  EXPECT_EQ(flat_parameters(Oscillator::declaration(), set, true)[1], 1e4);

  Experiment no_force;
  no_force.path = "run.csv";
  no_force.time = {0.0, 0.001};
  EXPECT_THAT([&] { input_table_from(Oscillator::declaration(), Oscillator::declaration().mode(""), no_force); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("run.csv")));
}

// ---------------------------------------------------------------------------------------------
// Random numbers and signals

TEST(Random, IsTheStandardEngineWithPortableTransforms) {
  // The standard fixes mt19937_64's 10000th output for the default seed 5489.
  std::mt19937_64 engine;
  engine.discard(9999);
  EXPECT_EQ(engine(), 9981545732273789042ull);
  Random a(7), b(7), c(8);
  for (int i = 0; i < 5; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    EXPECT_NE(x, c.normal());
  }
  // Moments of 2e5 normals: mean within 4 / sqrt(N) = 0.009, variance within 4 sqrt(2/N) = 0.013.
  Random r(stream_seed(42, "test"));
  const int n = 200000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.009);
  EXPECT_NEAR(sum2 / n - (sum / n) * (sum / n), 1.0, 0.013);
  EXPECT_NE(stream_seed(42, "sensor:y"), stream_seed(42, "sensor:v"));
  EXPECT_NE(stream_seed(42, "sensor:y"), stream_seed(43, "sensor:y"));
}

TEST(Signals, ElementaryShapes) {
  const std::vector<double> t = grid(1.0, 1e-3);
  SignalSpec step;
  step.type = SignalType::step;
  step.initial = 1.0;
  step.final_value = 3.0;
  step.time = 0.25;
  step.offset = 0.5;
  auto v = generate_signal(step, t, 1.0, 0);
  EXPECT_EQ(v[249], 1.5);
  EXPECT_EQ(v[250], 3.5);

  SignalSpec stair;
  stair.type = SignalType::stair;
  stair.levels = {0.0, 0.2, -0.1};
  stair.dwell = 0.3;
  stair.start = 0.1;
  v = generate_signal(stair, t, 1.0, 0);
  EXPECT_EQ(v[50], 0.0);
  EXPECT_EQ(v[150], 0.0);
  EXPECT_EQ(v[450], 0.2);
  EXPECT_EQ(v[750], -0.1);
  EXPECT_EQ(v[1000], -0.1);

  SignalSpec sine;
  sine.type = SignalType::sine;
  sine.amplitude = 2.0;
  sine.frequency = 5.0;
  v = generate_signal(sine, t, 1.0, 0);
  EXPECT_NEAR(v[50], 2.0, 1e-12);  // quarter period of 5 Hz = 50 ms

  SignalSpec chirp;
  chirp.type = SignalType::chirp;
  chirp.amplitude = 1.0;
  chirp.f_start = 1.0;
  chirp.f_end = 21.0;
  v = generate_signal(chirp, t, 1.0, 0);
  // Instantaneous frequency f0 + (f1 - f0) t / T: phase at t = 0.5 is 2 pi (0.5 + 20 * 0.125) = 2 pi 3.
  EXPECT_NEAR(v[500], 0.0, 1e-9);
  SignalSpec limited = sine;
  limited.limits = std::make_pair(-1.0, 1.5);
  v = generate_signal(limited, t, 1.0, 0);
  EXPECT_EQ(*std::max_element(v.begin(), v.end()), 1.5);
  EXPECT_EQ(*std::min_element(v.begin(), v.end()), -1.0);

  SignalSpec reference;
  reference.type = SignalType::reference;
  reference.levels = {0.0, 1.0};
  reference.dwell = 0.5;
  reference.ramp = 0.1;
  v = generate_signal(reference, t, 1.0, 0);
  EXPECT_EQ(v[499], 0.0);
  EXPECT_NEAR(v[550], 0.5, 1e-12);  // half way through the raised cosine
  EXPECT_EQ(v[600], 1.0);
  double max_jump = 0.0;
  for (std::size_t i = 1; i < v.size(); ++i) max_jump = std::max(max_jump, std::abs(v[i] - v[i - 1]));
  EXPECT_LT(max_jump, 1.0 * 3.1416 / 2.0 * 1e-3 / 0.1 * 1.01);  // max slope pi/2 x step / ramp
}

// Fourier coefficient magnitude of v at frequency f on a uniform grid covering whole periods.
double amplitude_at(const std::vector<double>& t, const std::vector<double>& v, double f) {
  double c = 0.0, s = 0.0;
  const std::size_t n = t.size() - 1;  // drop the endpoint: the grid covers [0, T)
  for (std::size_t i = 0; i < n; ++i) {
    c += v[i] * std::cos(2.0 * M_PI * f * t[i]);
    s += v[i] * std::sin(2.0 * M_PI * f * t[i]);
  }
  return 2.0 * std::hypot(c, s) / static_cast<double>(n);
}

TEST(Signals, MultisineAndPinkNoiseAreBandLimitedWithTheStatedLevel) {
  const std::vector<double> t = grid(2.0, 1e-3);
  SignalSpec multi;
  multi.type = SignalType::multisine;
  multi.amplitude = 0.8;
  multi.f_min = 1.0;
  multi.f_max = 20.0;
  const auto v = generate_signal(multi, t, 2.0, 0);
  double peak = 0.0;
  for (double x : v) peak = std::max(peak, std::abs(x));
  EXPECT_NEAR(peak, 0.8, 1e-12);
  // 39 equal harmonics at k / 2 s in [1, 20] Hz; Schroeder phases keep the crest factor low:
  // peak/rms < 2 (zero phases would give sqrt(2 K) = 8.8).
  const double rms = std::sqrt(std::inner_product(v.begin(), v.end() - 1, v.begin(), 0.0) / (t.size() - 1));
  EXPECT_LT(peak / rms, 2.0);
  EXPECT_NEAR(amplitude_at(t, v, 5.0), amplitude_at(t, v, 15.0), 1e-9);
  EXPECT_NEAR(amplitude_at(t, v, 25.0), 0.0, 1e-9);

  SignalSpec pink;
  pink.type = SignalType::pink_noise;
  pink.amplitude = 0.3;
  pink.f_min = 0.5;
  pink.f_max = 50.0;
  const auto p = generate_signal(pink, t, 2.0, 11);
  const auto p_again = generate_signal(pink, t, 2.0, 11);
  const auto p_other = generate_signal(pink, t, 2.0, 12);
  EXPECT_EQ(p, p_again);
  EXPECT_NE(p, p_other);
  // RMS over whole periods equals the analytic RMS (harmonics are orthogonal on the grid).
  const double prms = std::sqrt(std::inner_product(p.begin(), p.end() - 1, p.begin(), 0.0) / (t.size() - 1));
  EXPECT_NEAR(prms, 0.3, 1e-9);
  // Power ~ 1/f: amplitude ratio between 2 Hz and 32 Hz is sqrt(16) = 4; none outside the band.
  EXPECT_NEAR(amplitude_at(t, p, 2.0) / amplitude_at(t, p, 32.0), 4.0, 1e-6);
  EXPECT_NEAR(amplitude_at(t, p, 60.0), 0.0, 1e-9);
  EXPECT_NEAR(amplitude_at(t, p, 0.0) / 2.0, 0.0, 1e-9);  // no mean
}

TEST(Sensor, NoiseOffsetQuantisationAndSlowerRate) {
  const std::size_t m = 4;
  std::vector<double> fine_t, fine_v;
  for (int j = 0; j <= 4000; ++j) {
    fine_t.push_back(j / 4000.0);
    fine_v.push_back(std::sin(2.0 * M_PI * fine_t.back()));
  }
  SensorSpec quant;
  quant.quantisation = 0.01;
  quant.offset = 0.2;
  const auto q = apply_sensor(quant, fine_t, fine_v, m, 1);
  ASSERT_EQ(q.size(), 1001u);
  for (std::size_t k = 0; k < q.size(); ++k) {
    EXPECT_NEAR(q[k] / 0.01, std::round(q[k] / 0.01), 1e-9);
    EXPECT_NEAR(q[k], fine_v[k * m] + 0.2, 0.005 + 1e-12);
  }
  EXPECT_NEAR(quant.effective_noise(), 0.01 / std::sqrt(12.0), 1e-15);

  SensorSpec noisy;
  noisy.noise = 0.05;
  const auto n = apply_sensor(noisy, fine_t, fine_v, m, 2);
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t k = 0; k < n.size(); ++k) {
    const double e = n[k] - fine_v[k * m];
    sum += e;
    sum2 += e * e;
  }
  // 1001 samples: mean within 4 sigma / sqrt(N) = 0.0063, std within 4 sigma / sqrt(2N) = 0.0045.
  EXPECT_NEAR(sum / n.size(), 0.0, 0.0063);
  EXPECT_NEAR(std::sqrt(sum2 / n.size()), 0.05, 0.0045);

  SensorSpec slow;
  slow.sample_rate = 100.0;  // dataset at 1 kHz: each sensor value held for 10 samples
  const auto s = apply_sensor(slow, fine_t, fine_v, m, 3);
  EXPECT_EQ(s[13], fine_v[10 * m]);
  EXPECT_EQ(s[19], fine_v[10 * m]);
  EXPECT_EQ(s[20], fine_v[20 * m]);
}

// ---------------------------------------------------------------------------------------------
// generate

const char* kSpec = R"({
  "name": "toy_chirp",
  "description": "oscillator under a chirp force",
  "system": "oscillator",
  "parameters": {"load.damping": 40.0, "input.delay": 0.002},
  "effects": {"transport_delay": true},
  "duration": 1.0,
  "sample_rate": 1000,
  "seed": 42,
  "inputs": {"F": {"type": "sum", "terms": [
      {"type": "chirp", "amplitude": 20.0, "f_start": 1.0, "f_end": 30.0},
      {"type": "pink_noise", "amplitude": 5.0, "f_min": 1.0, "f_max": 100.0}]}},
  "sensors": {"y": {"noise": 1e-5, "offset": 2e-5, "quantisation": 1e-6},
              "a": {"noise": 0.01}},
  "outputs": ["y", "a"]
})";

std::string with_seed(const std::string& spec, const std::string& seed) {
  std::string s = spec;
  s.replace(s.find("\"seed\": 42"), 10, "\"seed\": " + seed);
  return s;
}

TEST(Generate, WritesContractDataSidecarAndTruthReproducibly) {
  const fs::path dir = fresh_dir("generate");
  const fs::path spec_path = dir / "spec.json";
  std::ofstream(spec_path) << kSpec;
  const GenerateSpec spec = read_generate_spec(spec_path.string());
  const GeneratedDataset data = generate_dataset(spec);
  ASSERT_TRUE(data.report.status.ok);
  EXPECT_EQ(data.report.integrator, Integrator::rosenbrock);
  const fs::path out1 = dir / "a", out2 = dir / "b", out3 = dir / "c";
  fs::create_directories(out1);
  fs::create_directories(out2);
  fs::create_directories(out3);
  write_generated_dataset(data, out1.string(), false);
  EXPECT_THROW(write_generated_dataset(data, out1.string(), false), InputError);  // exists, no --force
  write_generated_dataset(generate_dataset(read_generate_spec(spec_path.string())), out2.string(), false);
  for (const char* file : {"toy_chirp.csv", "toy_chirp.json", "toy_chirp.truth.json"}) {
    EXPECT_EQ(read_file(out1 / file), read_file(out2 / file)) << file << " differs for the same seed";
  }
  const GeneratedDataset other = generate_dataset(parse_generate_spec(with_seed(kSpec, "43"), spec_path.string()));
  EXPECT_NE(other.csv_text, data.csv_text);

  // The CSV loads through the data contract with its sidecar: t, F, y, a; noise stated per channel.
  const Experiment e = load_experiment((out1 / "toy_chirp.csv").string());
  ASSERT_EQ(e.size(), 1001u);
  EXPECT_EQ(e.rig, "simulated");
  ASSERT_NE(e.find("F"), nullptr);
  ASSERT_NE(e.find("y"), nullptr);
  ASSERT_NE(e.find("a"), nullptr);
  EXPECT_EQ(e.find("v"), nullptr);
  EXPECT_NEAR(e.find("y")->noise_std, std::sqrt(1e-10 + 1e-12 / 12.0), 1e-15);
  EXPECT_EQ(e.find("F")->noise_std, 0.0);

  // Measured y minus the noise-free simulation: mean = offset, std = effective noise (1001 samples:
  // 4-sigma bands 1.3e-6 on the mean, 9e-7 on the std).
  std::string clean_text = kSpec;
  clean_text.replace(clean_text.find("\"sensors\""), clean_text.find("\"outputs\"") - clean_text.find("\"sensors\""), "");
  const GeneratedDataset clean = generate_dataset(parse_generate_spec(clean_text, spec_path.string()));
  const auto& y = e.find("y")->values;
  const auto& y0 = clean.experiment.signals[1].values;
  ASSERT_EQ(clean.experiment.signals[1].name, "y");
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    sum += y[k] - y0[k];
    sum2 += (y[k] - y0[k]) * (y[k] - y0[k]);
  }
  const double mean = sum / y.size(), sd = std::sqrt(sum2 / y.size() - mean * mean);
  EXPECT_NEAR(mean, 2e-5, 1.3e-6);
  EXPECT_NEAR(sd, 1e-5, 9e-7);
  for (double v : y) EXPECT_NEAR(v / 1e-6, std::round(v / 1e-6), 1e-6);

  // Not an inverse crime, but consistent: RK4 on the sampled (linearly interpolated) inputs, as a
  // fit sees them, reproduces the Rosenbrock fine-grid data closely but not exactly. The force's
  // content up to 100 Hz is interpolated between 1 kHz samples (error ~ (w h)^2 / 8 = 5 % of the
  // 100 Hz part), but the 5 Hz resonance attenuates it ~ 400x: measured 1.0e-4 of the range;
  // asserted < 1e-3 (and > 0: the two paths really differ).
  ParameterSet truth = read_parameter_set((out1 / "toy_chirp.truth.json").string());
  EXPECT_EQ(truth.model, "oscillator");
  EXPECT_TRUE(truth.effect("transport_delay"));
  EXPECT_DOUBLE_EQ(truth.value("load.damping"), 40.0);
  EXPECT_DOUBLE_EQ(truth.value("input.delay"), 0.002);
  EXPECT_DOUBLE_EQ(truth.value("load.mass"), 10.0);  // table default
  EXPECT_EQ(truth.fit_configuration["generated_by"]["seed"], 42);
  ASSERT_EQ(truth.datasets.size(), 1u);
  EXPECT_EQ(truth.datasets[0].sha256, sha256_hex(read_file(out1 / "toy_chirp.csv")));
  const std::unique_ptr<SimulatedSystem> system = system_for(truth, "");
  const SimulationResult fit_view =
      simulate_experiment(*system, flat_parameters(system->declaration(), truth, false), e, SimulationOptions{});
  ASSERT_TRUE(fit_view.report.status.ok);
  double range = 0.0, worst = 0.0;
  for (std::size_t k = 0; k < y0.size(); ++k) {
    range = std::max(range, std::abs(y0[k]));
    worst = std::max(worst, std::abs(fit_view.experiment.signals[0].values[k] - y0[k]));
  }
  ::testing::Test::RecordProperty("rk4_vs_generated_worst_over_range", std::to_string(worst / range));
  EXPECT_GT(range, 1e-4);
  EXPECT_LT(worst, 1e-3 * range);
  EXPECT_GT(worst, 0.0);
  fs::remove_all(dir);
}

struct BadSpec {
  std::string label;
  std::string from;       ///< text of kSpec to replace
  std::string to;
  std::string message;    ///< expected substring
};

class GenerateSpecErrors : public ::testing::TestWithParam<BadSpec> {};

TEST_P(GenerateSpecErrors, NameFileLineColumnAndWhatWasExpected) {
  const BadSpec& c = GetParam();
  std::string text = kSpec;
  const std::size_t at = text.find(c.from);
  ASSERT_NE(at, std::string::npos) << c.from;
  text.replace(at, c.from.size(), c.to);
  try {
    generate_dataset(parse_generate_spec(text, "specs/bad.json"));
    FAIL() << "no error for " << c.label;
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), MatchesRegex("specs/bad\\.json(:[0-9]+:[0-9]+)?: .*")) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(c.message));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, GenerateSpecErrors,
    ::testing::Values(
        BadSpec{"syntax", "\"seed\": 42,", "\"seed\": 42,,", "not valid JSON"},
        BadSpec{"unknown key", "\"seed\": 42,", "\"seed\": 42, \"sead\": 1,", "unknown key 'sead' in generate spec"},
        BadSpec{"float seed", "\"seed\": 42", "\"seed\": 4.2", "seed must be an integer"},
        BadSpec{"no seed", "\"seed\": 42,", "", "missing required key 'seed'"},
        BadSpec{"negative duration", "\"duration\": 1.0", "\"duration\": -1", "duration must be > 0 s"},
        BadSpec{"unknown signal", "\"type\": \"chirp\"", "\"type\": \"chrip\"", "unknown signal type 'chrip'"},
        BadSpec{"missing amplitude", "\"amplitude\": 20.0, ", "", "missing required key 'amplitude'"},
        BadSpec{"string number", "\"f_end\": 30.0", "\"f_end\": \"30\"", "'f_end' must be a number, found string"},
        BadSpec{"bad key in signal", "\"f_end\": 30.0", "\"f_end\": 30.0, \"f_stop\": 3",
                "unknown key 'f_stop' in input 'F' term 0 (chirp)"},
        BadSpec{"empty band", "\"f_min\": 1.0, \"f_max\": 100.0", "\"f_min\": 0.1, \"f_max\": 0.2",
                "no harmonic of 1/period"},
        BadSpec{"unknown system", "\"system\": \"oscillator\"", "\"system\": \"boom2\"", "unknown system 'boom2'"},
        BadSpec{"unsupported effect", "\"transport_delay\": true", "\"coulomb_friction\": true",
                "does not support effect(s) coulomb_friction"},
        BadSpec{"unknown parameter", "\"load.damping\"", "\"load.dampnig\"", "nearest known name: 'load.damping'"},
        BadSpec{"parameter outside domain", "\"input.delay\": 0.002", "\"input.delay\": -1", "outside the model's domain"},
        BadSpec{"missing input", "\"inputs\": {\"F\"", "\"inputs\": {\"G\"", "input 'G' is not read"},
        BadSpec{"unknown sensor", "\"a\": {\"noise\": 0.01}", "\"v\": {\"noise\": 0.01}", "sensor 'v' is not a written channel"},
        BadSpec{"negative noise", "\"noise\": 0.01", "\"noise\": -0.01", "noise must be a standard deviation >= 0"},
        BadSpec{"unknown output", "\"outputs\": [\"y\", \"a\"]", "\"outputs\": [\"y\", \"theta\"]",
                "has no output 'theta'; its outputs: y, v, a"},
        BadSpec{"unknown mode", "\"system\": \"oscillator\",", "\"system\": \"oscillator\", \"mode\": \"closed_loop\",",
                "no mode 'closed_loop'"},
        BadSpec{"structure option of another system", "\"system\": \"oscillator\",",
                "\"system\": \"oscillator\", \"opening_interpolation\": \"linear\",",
                "system 'oscillator' has no structure option 'opening_interpolation'"}));

TEST(Generate, BoomWithLinearOpeningTablesRecordsTheChoice) {
  // A structure option is a top-level key; the truth file records every option's choice, and the
  // straight-line tables give other pressures than the cubic between the table points.
  auto spec = [](const std::string& structure) {
    return std::string(R"({"name": "boom_linear", "system": "boom", )") + structure +
           R"("duration": 0.6, "sample_rate": 250, "seed": 3,
              "inputs": {"u": {"type": "sine", "amplitude": 0.3, "frequency": 2.0},
                         "pS": {"type": "constant", "value": 2.0e7}, "pT": {"type": "constant", "value": 2.0e5}},
              "outputs": ["pA"]})";
  };
  const GeneratedDataset linear =
      generate_dataset(parse_generate_spec(spec(R"("opening_interpolation": "linear", )"), "linear.json"));
  const GeneratedDataset cubic = generate_dataset(parse_generate_spec(spec(""), "cubic.json"));
  const ParameterSet truth = parameter_set_from_text(linear.truth_text, "truth.json");
  EXPECT_EQ(truth.structure.at("opening_interpolation"), "linear");
  EXPECT_EQ(parameter_set_from_text(cubic.truth_text, "truth.json").structure.at("opening_interpolation"),
            "monotone_cubic");
  const auto& a = linear.experiment.find("pA")->values;
  const auto& b = cubic.experiment.find("pA")->values;
  double largest = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) largest = std::max(largest, std::abs(a[k] - b[k]));
  EXPECT_GT(largest, 1e4);  // [Pa]: more than 0.1 bar apart
}

TEST(GenerateSpecErrors, PointAtTheRightLine) {
  std::string text = kSpec;
  text.replace(text.find("\"f_end\": 30.0"), 13, "\"f_end\": -30.0");
  try {
    parse_generate_spec(text, "bad.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 11);  // the chirp term's line
    EXPECT_THAT(e.what(), HasSubstr("f_start and f_end must be > 0 Hz"));
    EXPECT_THAT(e.what(), HasSubstr("(at /inputs/F/terms/0)"));
  }
}

TEST(Generate, DivergingTruthIsARunFailureNamingTheState) {
  std::string text = kSpec;
  text.replace(text.find("\"load.damping\": 40.0"), 20, "\"load.damping\": -3000");
  EXPECT_THAT([&] { generate_dataset(parse_generate_spec(text, "spec.json")); },
              ::testing::ThrowsMessage<RunFailure>(HasSubstr("diverged")));
}

// The command line, with what this build has registered (the toy lives only in this test).
TEST(GenerateCommand, UnknownSystemExitsTwoWithTheMessage) {
  const fs::path dir = fresh_dir("cli");
  std::string text = kSpec;
  text.replace(text.find("\"system\": \"oscillator\""), 22, "\"system\": \"no_such_system\"");
  std::ofstream(dir / "spec.json") << text;
  const std::string command = std::string(HYDROID_BINARY) + " generate " + (dir / "spec.json").string() + " -o " +
                              dir.string() + " 2> " + (dir / "err.txt").string();
  const int status = std::system(command.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_THAT(read_file(dir / "err.txt"), HasSubstr("unknown system 'no_such_system'; registered systems:"));
  EXPECT_THAT(read_file(dir / "err.txt"), HasSubstr("spec.json:4:13"));
  fs::remove_all(dir);
}

TEST(SimulateCommand, HelpStatesTheStepRule) {
  const fs::path dir = fresh_dir("help");
  const std::string command =
      std::string(HYDROID_BINARY) + " simulate --help > " + (dir / "help.txt").string() + " 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(command.c_str())), 0);
  const std::string help = read_file(dir / "help.txt");
  EXPECT_THAT(help, HasSubstr("h = 2 / |lambda|max"));
  EXPECT_THAT(help, HasSubstr("rosenbrock"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hydroid
