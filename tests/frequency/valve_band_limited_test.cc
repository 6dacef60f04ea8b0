// Issue 13, item 4: a valve-stage chirp that stops below where a second-order valve is
// identifiable. The "valve" is the servo-hydraulic actuator's published model
//     G(s) = 9045.99 / ((s + 183.83)(s + 48.58)),  static gain 9045.99/(183.83·48.58) = 1.0129,
// driven by a logarithmic chirp 0.5-20 Hz (w_top = 125.7 rad/s) sampled at 2 kHz, with white noise
// on the measured output. The response is simulated here from the state space of G (controllable
// form) by exact exponentials of a fine step (1/40 of a sample) with the analytic chirp held at
// the step's midpoint: a rectangle filter centred on the step, zero phase and magnitude error
// below (w h)^2/24 = 1e-7 at 20 Hz. Neither the FRF estimator nor the fit code is used to make it.
//
// Tolerances. The poles and the gain are checked against 4σ of the fit's covariance
// (ceres::Covariance on residuals weighted by the coherence-based 1σ of each line, Bendat &
// Piersol eq. 9.90). For a deterministic chirp that σ overstates the scatter (B&P's formula is
// for random data): chi^2/(n - k) is about 0.15 here, so the test first checks chi^2/(n - k) < 1
// (σ is not too small, the 4σ bound is not too tight) and then that σ still resolves what matters
// (p2 to 1 %, the gain's 1.3 % offset from 1 by more than 5σ).

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "ident/data/experiment.h"
#include "ident/frequency/frf.h"
#include "ident/frequency/valve_model_selection.h"
#include "ident/params/parameter_set.h"
#include "tests/support/command_line.h"

namespace hydroid {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;
constexpr double kNumerator = 9045.99, kPole1 = 48.58, kPole2 = 183.83;
constexpr double kDcGain = kNumerator / (kPole1 * kPole2);
constexpr double kSamplePeriod = 1.0 / 2000.0;
constexpr double kDuration = 60.0;           // [s]
constexpr double kLow = 0.5, kHigh = 20.0;   // chirp [Hz]
constexpr double kAmplitude = 0.1;           // command amplitude [-]
constexpr double kOutputNoise = 1e-3;        // 1σ on the measured output [-], 1 % of the output near DC

struct Record {
  std::vector<double> t, u, x;
};

/// Logarithmic chirp u(t) = A sin(2 pi f0 T/ln(f1/f0) (e^{t ln(f1/f0)/T} - 1)).
double chirp(double t) {
  const double k = std::log(kHigh / kLow) / kDuration;
  return kAmplitude * std::sin(2.0 * kPi * kLow * (std::exp(k * t) - 1.0) / k);
}

const Record& record() {
  static const Record r = [] {
    // x'' + (p1 + p2) x' + p1 p2 x = N u in controllable form: s = [x, x'].
    Eigen::Matrix3d augmented = Eigen::Matrix3d::Zero();
    augmented(0, 1) = 1.0;
    augmented(1, 0) = -kPole1 * kPole2;
    augmented(1, 1) = -(kPole1 + kPole2);
    augmented(1, 2) = kNumerator;
    const int substeps = 40;
    const double h = kSamplePeriod / substeps;
    const Eigen::Matrix3d step = (augmented * h).exp();  // [s; u] -> [s(t + h); u], u held
    Record out;
    const std::size_t n = std::size_t(kDuration / kSamplePeriod);
    std::mt19937_64 rng(13);
    std::normal_distribution<double> noise(0.0, kOutputNoise);
    Eigen::Vector3d z = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      const double t = double(i) * kSamplePeriod;
      out.t.push_back(t);
      out.u.push_back(chirp(t));
      out.x.push_back(z(0) + noise(rng));
      for (int k = 0; k < substeps; ++k) {
        z(2) = chirp(t + (k + 0.5) * h);
        z = step * z;
      }
    }
    return out;
  }();
  return r;
}

/// Welch H1 of x/u: 4096-sample segments (0.49 Hz lines from 0.98 Hz) overlapped 75 % so each
/// swept frequency is seen by several segments. Longer segments bias the poles on a chirp (at
/// 16384 p2 comes out 0.7 % high against a 0.12 % 1σ): the sweep crosses many lines per segment.
frequency::Frf measured_frf() {
  frequency::FrfOptions o;
  o.segment_length = 4096;
  o.overlap = 0.75;
  const frequency::FrfEstimate e = frequency::estimate_frf(record().u, record().x, kSamplePeriod, o);
  if (!e.ok) throw std::runtime_error(e.reason);
  return e.frf;
}

frequency::FitOptions band(bool free_gain) {
  frequency::FitOptions o;
  o.minimum_frequency = 0.9;
  o.maximum_frequency = 19.0;
  o.minimum_coherence = 0.9;
  o.valve_free_gain = free_gain;
  return o;
}

const frequency::ValveModelFit& candidate(const frequency::ValveSelection& s, frequency::ValveModel m) {
  for (const auto& c : s.candidates)
    if (c.model == m) return c;
  throw std::runtime_error("no candidate");
}

void print(const frequency::ValveSelection& s) {
  for (const auto& c : s.candidates) {
    std::printf("  %-22s ok %d cost %10.4g BIC %10.4g :", frequency::valve_model_name(c.model), c.ok, c.cost,
                c.criterion);
    for (std::size_t i = 0; i < c.names.size(); ++i)
      std::printf(" %s = %.6g (%.3g)", c.names[i].c_str(), c.value[i], c.sigma[i]);
    std::printf("\n");
  }
  std::printf("  chosen %s: %s\n", frequency::valve_model_name(s.chosen_fit().model), s.why.c_str());
  for (const auto& w : s.warnings) std::printf("  warning: %s\n", w.c_str());
}

TEST(ValveBandLimited, FreeGainChoosesTheRealPolePairWithTheTruePolesAndGain) {
  const frequency::ValveSelection s = frequency::select_valve_model(measured_frf(), band(true));
  ASSERT_TRUE(s.ok) << s.reason;
  print(s);
  // The highest line at or below 19 Hz (lines every 2000/4096 Hz).
  EXPECT_LE(s.band_top, 2.0 * kPi * 19.0);
  EXPECT_GT(s.band_top, 2.0 * kPi * (19.0 - 2000.0 / 4096.0));
  const frequency::ValveModelFit& f = s.chosen_fit();
  ASSERT_EQ(f.model, frequency::ValveModel::kRealPolePair) << s.why;
  ASSERT_TRUE(f.covariance_ok);
  const double dof = double(s.residuals - f.names.size());
  EXPECT_LT(2.0 * f.cost / dof, 1.0);
  EXPECT_NEAR(f.value_of("valve.pole_1"), kPole1, 4.0 * f.sigma[0]);
  EXPECT_NEAR(f.value_of("valve.pole_2"), kPole2, 4.0 * f.sigma[1]);
  EXPECT_NEAR(f.value_of("valve.dc_gain"), kDcGain, 4.0 * f.sigma[2]);
  // The noise resolves both poles and the 1.3 % gain offset from 1.
  EXPECT_LT(f.sigma[1], 0.01 * kPole2);
  EXPECT_LT(5.0 * f.sigma[2], kDcGain - 1.0);
  // The second-order fit is overdamped with its upper pole above the band: wnv, zeta_v named.
  ASSERT_GE(s.warnings.size(), 2u);
  EXPECT_THAT(s.warnings[0], HasSubstr("valve.natural_frequency not identified"));
  EXPECT_THAT(s.warnings[0], HasSubstr("upper pole lies above the band's top"));
  EXPECT_THAT(s.warnings[1], HasSubstr("valve.damping_ratio not identified"));
  // The criterion's margin over each alternative is stated, not just the winner.
  for (const auto& c : s.candidates)
    if (c.model != f.model) EXPECT_GT(c.criterion, f.criterion) << frequency::valve_model_name(c.model);
}

TEST(ValveBandLimited, FixedGainWarnsThatTheSecondOrderIsNotIdentified) {
  // The issue's situation: K fixed at 1 while the data have 1.013.
  const frequency::ValveSelection s = frequency::select_valve_model(measured_frf(), band(false));
  ASSERT_TRUE(s.ok) << s.reason;
  print(s);
  const frequency::ValveModelFit& second = candidate(s, frequency::ValveModel::kSecondOrderDelay);
  ASSERT_TRUE(second.ok);
  ASSERT_GE(s.warnings.size(), 2u);
  EXPECT_THAT(s.warnings[0], HasSubstr("valve.natural_frequency not identified"));
  EXPECT_THAT(s.warnings[1], HasSubstr("valve.damping_ratio not identified"));
  EXPECT_EQ(s.chosen_fit().model, frequency::ValveModel::kRealPolePair) << s.why;
}

TEST(ValveBandLimited, ServovalveChirpKeepsTheSecondOrderWithoutWarning) {
  // Control: the bundled servovalve chirp (2-400 Hz past the 150 Hz corner), as
  // fits/frf_valve_servovalve.json estimates and fits it.
  const Experiment e = load_experiment(std::string(HYDROID_SOURCE_DIR) + "/datasets/table_valve_chirp.csv");
  frequency::FrfOptions o;
  o.segment_length = 2048;
  o.overlap = 0.75;
  const frequency::FrfEstimate est = frequency::estimate_frf(e, "u", "x", o);
  ASSERT_TRUE(est.ok) << est.reason;
  frequency::FitOptions fit;
  fit.minimum_frequency = 3.0;
  fit.maximum_frequency = 380.0;
  fit.minimum_coherence = 0.95;
  for (bool free_gain : {false, true}) {
    fit.valve_free_gain = free_gain;
    const frequency::ValveSelection s = frequency::select_valve_model(est.frf, fit);
    ASSERT_TRUE(s.ok) << s.reason;
    print(s);
    EXPECT_EQ(s.chosen_fit().model, frequency::ValveModel::kSecondOrderDelay) << s.why;
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
  }
}

class ValveBandLimitedCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hydroid_valve_band_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ValveBandLimitedCommand, FitCommandReportsTheCandidatesTheWarningAndRecordsTheChoice) {
  {
    std::ofstream csv(dir_ / "chirp.csv");
    csv << "t,u,x\n";
    char line[96];
    for (std::size_t i = 0; i < record().t.size(); ++i) {
      std::snprintf(line, sizeof line, "%.6f,%.9g,%.9g\n", record().t[i], record().u[i], record().x[i]);
      csv << line;
    }
    std::ofstream(dir_ / "chirp.json") << R"({"description": "G(s) = 9045.99/((s+183.83)(s+48.58)), log chirp 0.5-20 Hz",
      "units": {"u": "1", "x": "1"}, "noise": {"x": 0.001}})";
    std::ofstream(dir_ / "valve.json") << R"({"model": "frequency",
      "options": {"stage": "valve", "input": "u", "output": "x", "segment": 4096, "overlap": 0.75,
                  "band": [0.9, 19], "minimum_coherence": 0.9, "dc_gain": "free"},
      "experiments": ["chirp.csv"]})";
    std::ofstream(dir_ / "fixed.json") << R"({"model": "frequency",
      "options": {"stage": "valve", "input": "u", "output": "x", "segment": 4096, "overlap": 0.75,
                  "band": [0.9, 19], "minimum_coherence": 0.9},
      "experiments": ["chirp.csv"]})";
  }
  const test_support::CommandRun r = test_support::run_hydroid("fit " + (dir_ / "valve.json").string());
  ASSERT_EQ(r.code, 0) << r.output;
  std::cout << r.output;
  EXPECT_THAT(r.output, HasSubstr("valve model candidates (static gain K free; BIC = chi^2 + k ln n"));
  EXPECT_THAT(r.output, HasSubstr("chosen: real_pole_pair"));
  const ParameterSet set = read_parameter_set((dir_ / "valve.params.json").string());
  EXPECT_EQ(set.fit_quality["details"]["valve_model"]["chosen"], "real_pole_pair");
  EXPECT_EQ(set.fit_quality["details"]["valve_model"]["candidates"].size(), 4u);
  EXPECT_TRUE(set.find("valve.pole_1")->free);
  EXPECT_NEAR(set.value("valve.pole_1"), kPole1, 4.0 * *set.find("valve.pole_1")->standard_error);
  EXPECT_NEAR(set.value("valve.pole_2"), kPole2, 4.0 * *set.find("valve.pole_2")->standard_error);
  EXPECT_NEAR(set.value("valve.dc_gain"), kDcGain, 4.0 * *set.find("valve.dc_gain")->standard_error);
  // The reduced lag's rows carry their table's unit (models/linear/valve_lag.h), as every other row.
  EXPECT_EQ(set.find("valve.pole_1")->unit, "rad/s");
  EXPECT_EQ(set.find("valve.pole_2")->unit, "rad/s");
  EXPECT_EQ(set.find("valve.dc_gain")->unit, "-");
  // The eq. (17) form for the hydraulic stage: wnv = sqrt(p1 p2), zeta_v = (p1 + p2)/(2 wnv), D = 0.
  EXPECT_FALSE(set.find("valve.natural_frequency")->free);
  EXPECT_NEAR(set.value("valve.natural_frequency"), std::sqrt(set.value("valve.pole_1") * set.value("valve.pole_2")),
              1e-9 * set.value("valve.natural_frequency"));
  EXPECT_EQ(set.value("valve.delay"), 0.0);

  // K fixed (the default): the warning names wnv and zeta_v, in the summary and the file.
  const test_support::CommandRun fixed = test_support::run_hydroid("fit " + (dir_ / "fixed.json").string());
  ASSERT_EQ(fixed.code, 0) << fixed.output;
  std::cout << fixed.output;
  EXPECT_THAT(fixed.output, HasSubstr("warning: valve.natural_frequency not identified"));
  EXPECT_THAT(fixed.output, HasSubstr("overdamped"));
  EXPECT_THAT(fixed.output, HasSubstr("warning: valve.damping_ratio not identified"));
  const ParameterSet f = read_parameter_set((dir_ / "fixed.params.json").string());
  ASSERT_GE(f.fit_quality["warnings"].size(), 2u);
  EXPECT_THAT(f.fit_quality["warnings"][0].get<std::string>(), HasSubstr("valve.natural_frequency not identified"));
}

}  // namespace
}  // namespace hydroid
