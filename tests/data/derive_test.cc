// The "derive" and "decimate" blocks of a sidecar and of a configuration's experiment entry, through
// load_experiment: values against analytic signals, units, propagated noise, samples dropped at the
// ends, and errors located at the JSON key.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "ident/core/input_error.h"
#include "ident/data/derive.h"
#include "ident/data/experiment.h"
#include "ident/fit/fit_config.h"
#include "tests/data/temp_files.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;
using testing_data::input_error_message;
using testing_data::write_temp;

constexpr double pi = 3.14159265358979323846;
constexpr double fs = 1000.0;
constexpr double wy = 2 * pi * 2.0;  // y = 0.1 sin(2 pi 2 t) m

/// CSV at 1 kHz, `samples` rows: t, y [mm], vir [V] = (100 N + 50 N sin(w t)) / 35.15 N/V,
/// pA, pB [bar].
std::string bench_csv(std::size_t samples) {
  std::string text = "t,y_mm,vir,pA,pB\n";
  char line[160];
  for (std::size_t i = 0; i < samples; ++i) {
    const double t = static_cast<double>(i) / fs;
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g\n", t, 100.0 * std::sin(wy * t),
                  (100.0 + 50.0 * std::sin(wy * t)) / 35.15, 50.0 + 10.0 * std::cos(wy * t), 20.0);
    text += line;
  }
  return text;
}

/// Writes NAME.csv and NAME.json; returns the CSV path.
std::string write_pair(const std::string& name, const std::string& csv, const std::string& sidecar) {
  write_temp(name + ".json", sidecar);
  return write_temp(name + ".csv", csv);
}

const std::string units_part =
    R"("units": {"y_mm": "mm", "vir": "V", "pA": "bar", "pB": "bar"}, "columns": {"y_mm": "y"},
  "noise": {"y_mm": 0.01, "vir": 0.002, "pA": 0.05, "pB": 0.05})";

TEST(Derive, GainDifferenceAndDerivativesOfTheFrictionBenchFormat) {
  const std::string sidecar = "{" + units_part + R"(,
  "derive": [
    {"name": "F",  "gain": {"of": "vir", "factor": 35.15, "offset": 0.0}, "unit": "N"},
    {"name": "pL", "difference": ["pA", "pB"]},
    {"name": "p_sum", "sum": ["pA", "pB"]},
    {"name": "v",  "derivative": {"of": "y", "order": 1},
                   "filter": {"type": "butterworth", "order": 4, "cutoff": 30.0}},
    {"name": "a",  "derivative": {"of": "y", "order": 2},
                   "filter": {"type": "savitzky_golay", "window": 31, "order": 3}}
  ]})";
  const std::string path = write_pair("bench", bench_csv(2001), sidecar);
  const Experiment e = load_experiment(path);

  const Signal* F = e.find("F");
  const Signal* v = e.find("v");
  const Signal* a = e.find("a");
  ASSERT_NE(F, nullptr);
  ASSERT_NE(v, nullptr);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(F->si_unit, "N");
  EXPECT_EQ(v->si_unit, "m/s");
  EXPECT_EQ(a->si_unit, "m/s^2");
  EXPECT_EQ(e.find("pL")->si_unit, "Pa");
  EXPECT_THAT(v->derivation, HasSubstr("derivative order 1 of y, Butterworth order 4 zero-phase"));
  EXPECT_THAT(a->derivation, HasSubstr("Savitzky-Golay window 31 order 3"));
  EXPECT_THAT(F->derivation, HasSubstr("gain: 35.15 N per V of vir"));
  EXPECT_EQ(F->hold, InputHold::linear);

  // Trimmed to the common valid range: the Butterworth transient + 2 (five-point stencil) per end
  // is the widest loss (SG loses 15). Recorded signals are trimmed with it.
  ASSERT_EQ(e.processing.size(), 1u);
  const std::size_t lost = e.processing[0].dropped_start;
  EXPECT_EQ(e.processing[0].dropped_end, lost);
  EXPECT_GT(lost, 15u);
  EXPECT_EQ(e.size(), 2001u - 2 * lost);
  EXPECT_EQ(e.find("y")->values.size(), e.size());
  EXPECT_NEAR(e.time.front(), lost / fs, 1e-12);
  EXPECT_THAT(v->derivation, HasSubstr(std::to_string(lost) + "+" + std::to_string(lost) + " samples lost"));

  for (std::size_t i = 0; i < e.size(); ++i) {
    const double t = e.time[i];
    // Gain: exact up to the CSV's 17 digits.
    ASSERT_NEAR(F->values[i], 100.0 + 50.0 * std::sin(wy * t), 1e-9);
    ASSERT_NEAR(e.find("pL")->values[i], 1e5 * (30.0 + 10.0 * std::cos(wy * t)), 1e-6);
    ASSERT_NEAR(e.find("p_sum")->values[i], 1e5 * (70.0 + 10.0 * std::cos(wy * t)), 1e-6);
    // v = 0.1 w cos(w t): 2 Hz is far below 30 Hz (filter gain 1 - 1e-23), stencil error
    // (w h)^4 / 30 = 1e-10; 1e-7 relative to the amplitude 1.26 m/s covers rounding.
    ASSERT_NEAR(v->values[i], 0.1 * wy * std::cos(wy * t), 1e-7 * 0.1 * wy) << t;
    // a = -0.1 w^2 sin(w t): for an even derivative a cubic fit acts as a quadratic, and the t^4
    // Taylor term (w tau)^4 / 24 enters the u^2 coefficient with 6/7 (Legendre expansion of u^4 on
    // [-1, 1]): relative error (w T)^2 / 14 = 2.5e-3 for T = 15 ms; 1.2 x that for the discrete window.
    const double half_window = 0.015;
    ASSERT_NEAR(a->values[i], -0.1 * wy * wy * std::sin(wy * t),
                1.2 * std::pow(wy * half_window, 2) / 14.0 * 0.1 * wy * wy) << t;
  }

  // Noise: gain 35.15 * 0.002 V; difference sqrt(2) * 0.05 bar; sum the same.
  EXPECT_NEAR(F->noise_std, 35.15 * 0.002, 1e-12);
  EXPECT_NEAR(e.find("pL")->noise_std, std::sqrt(2.0) * 0.05e5, 1e-9);
  // v: white noise of y (0.01 mm, flat spectrum over [0, fs/2]) through the pair and the stencil:
  // var = sigma^2 (2/fs) int_0^{fs/2} |D(f)|^2 |H_zp(f)|^2 df with the analytic pre-warped pair
  // |H_zp| = 1 / (1 + (tan(pi f/fs) / tan(pi f1/fs))^8) and the stencil D = (8 sin(wh) - sin(2wh)) / 6h.
  // The midpoint sum over 50 000 bins is exact to < 1e-4; the operator's impulse response is
  // truncated far below that, so 0.2 %.
  const double w1 = std::tan(pi * 30.0 / fs) / std::pow(std::sqrt(2.0) - 1.0, 1.0 / 8.0);
  double integral = 0.0;
  const int bins = 50000;
  for (int k = 0; k < bins; ++k) {
    const double f = (k + 0.5) * (fs / 2) / bins;
    const double wh = 2 * pi * f / fs;
    const double d = (8 * std::sin(wh) - std::sin(2 * wh)) / 6.0 * fs;
    const double h = 1.0 / (1.0 + std::pow(std::tan(pi * f / fs) / w1, 8));
    integral += d * d * h * h * (fs / 2) / bins;
  }
  EXPECT_NEAR(v->noise_std / (0.01e-3 * std::sqrt(2.0 / fs * integral)), 1.0, 2e-3);
}

TEST(Derive, SavitzkyGolayNoiseGainIsTheRootSumOfSquaredWeights) {
  // First derivative with a straight-line fit over 2m+1 = 5 samples: weights j / (h sum j^2),
  // sum j^2 = 10, so the white-noise gain is 1 / (h sqrt(10)).
  const std::string sidecar = "{" + units_part + R"(, "derive": [
    {"name": "v", "derivative": {"of": "y", "order": 1}, "filter": {"type": "savitzky_golay", "window": 5, "order": 1}}]})";
  const Experiment e = load_experiment(write_pair("sg_noise", bench_csv(200), sidecar));
  EXPECT_NEAR(e.find("v")->noise_std, 0.01e-3 * fs / std::sqrt(10.0), 1e-12);
  EXPECT_EQ(e.size(), 196u);  // (5 - 1) / 2 = 2 per end
}

TEST(Derive, AGainIntoACommandRoleTakesTheRolesDefaultHold) {
  // A command logged in volts becomes u through a gain: held like a recorded u, unless the
  // operand's hold was declared.
  const std::string csv = "t,cmd_V,p_V\n0,0,1\n0.001,1,2\n0.002,2,3\n";
  const std::string derive =
      R"("derive": [{"name": "u", "gain": {"of": "cmd_V", "factor": 0.1}},
                    {"name": "theta_ref", "gain": {"of": "p_V", "factor": 0.1}, "unit": "rad"}])";
  const Experiment defaulted = load_experiment(write_pair("gain_hold_default", csv, "{" + derive + "}"));
  EXPECT_EQ(defaulted.find("u")->hold, InputHold::zero_order);
  const Experiment declared =
      load_experiment(write_pair("gain_hold_declared", csv, R"({"hold": {"cmd_V": "linear"}, )" + derive + "}"));
  EXPECT_EQ(declared.find("u")->hold, InputHold::linear);
  EXPECT_EQ(declared.find("theta_ref")->hold, InputHold::zero_order);
}

TEST(Derive, KiloNewtonGainIsConvertedToSI) {
  // factor in kN per V: F_SI = 1000 * (0.03515 * vir + 0.1).
  const std::string sidecar = "{" + units_part + R"(, "derive": [
    {"name": "F", "gain": {"of": "vir", "factor": 0.03515, "offset": 0.1}, "unit": "kN"}]})";
  const Experiment e = load_experiment(write_pair("kilo", bench_csv(10), sidecar));
  EXPECT_NEAR(e.find("F")->values[0], 100.0 + 100.0, 1e-9);
  EXPECT_EQ(e.find("F")->si_unit, "N");
  EXPECT_EQ(e.size(), 10u);  // a gain loses nothing
}

TEST(Derive, ConfigurationBlockIsAppliedAfterTheSidecarAndMayUseItsSignals) {
  const std::string sidecar = "{" + units_part + R"(, "derive": [
    {"name": "F", "gain": {"of": "vir", "factor": 35.15}, "unit": "N"}]})";
  const std::string data = write_pair("config_after", bench_csv(100), sidecar);
  const std::string config_text = R"({"model": "friction_force_balance", "experiments": [
    {"path": ")" + data + R"(", "derive": [{"name": "F_half", "gain": {"of": "F", "factor": 0.5}, "unit": "N"}]}]})";
  const fit::FitConfig config = fit::parse_fit_config(config_text, "/tmp/config.json");
  const Experiment e = load_experiment(config.experiments[0].path, config.experiments[0].options);
  EXPECT_NEAR(e.find("F_half")->values[0], 50.0, 1e-9);
  EXPECT_THAT(e.find("F_half")->derivation, HasSubstr("(configuration)"));
}

TEST(Derive, ErrorsNameTheSidecarLineOfTheOffendingKey) {
  const std::string csv = bench_csv(50);
  // Unknown operand, on line 3 of the sidecar.
  std::string message = input_error_message([&] {
    load_experiment(write_pair("bad_operand", csv, "{\n\"derive\": [\n {\"name\": \"F\", \"gain\": {\"of\": \"vvir\"}}]}"));
  });
  EXPECT_THAT(message, HasSubstr("bad_operand.json:3:"));
  EXPECT_THAT(message, HasSubstr("unknown operand 'vvir'"));
  EXPECT_THAT(message, HasSubstr("t, y_mm, vir, pA, pB"));

  // Unknown key inside an entry.
  message = input_error_message([&] {
    load_experiment(write_pair("bad_key", csv, "{\"derive\": [\n{\"name\": \"F\",\n \"gian\": {\"of\": \"vir\"}}]}"));
  });
  EXPECT_THAT(message, HasSubstr("bad_key.json:3:"));
  EXPECT_THAT(message, HasSubstr("unknown key \"gian\""));

  // Unit mismatch in a difference: pA [Pa] - y [m], located at the second operand.
  message = input_error_message([&] {
    load_experiment(write_pair("bad_units", csv, "{" + units_part + ",\n\"derive\": [{\"name\": \"d\",\n \"difference\": [\"pA\",\n \"y\"]}]}"));
  });
  EXPECT_THAT(message, HasSubstr("bad_units.json:5:"));
  EXPECT_THAT(message, HasSubstr("pA is in Pa and y in m"));

  // Even Savitzky-Golay window, located at "window".
  message = input_error_message([&] {
    load_experiment(write_pair("bad_window", csv,
                               "{\"derive\": [{\"name\": \"v\", \"derivative\": {\"of\": \"vir\", \"order\": 1},\n"
                               " \"filter\": {\"type\": \"savitzky_golay\",\n \"window\": 10, \"order\": 3}}]}"));
  });
  EXPECT_THAT(message, HasSubstr("bad_window.json:3:"));
  EXPECT_THAT(message, HasSubstr("/derive/0/filter/window"));
  EXPECT_THAT(message, HasSubstr("window must be odd"));

  // Cut-off above Nyquist (500 Hz at 1 kHz), found when applied, located at "cutoff".
  message = input_error_message([&] {
    load_experiment(write_pair("bad_cutoff", csv,
                               "{\"derive\": [{\"name\": \"v\", \"derivative\": {\"of\": \"vir\", \"order\": 1},\n"
                               " \"filter\": {\"type\": \"butterworth\", \"order\": 4,\n \"cutoff\": 600}}]}"));
  });
  EXPECT_THAT(message, HasSubstr("bad_cutoff.json:3:"));
  EXPECT_THAT(message, HasSubstr("below the Nyquist frequency"));

  // A standard name in another unit loads (like a column), and is refused where a model reads it
  // in its role (Experiment::bind): v from a pressure comes out in Pa/s.
  const Experiment odd = load_experiment(write_pair("odd_standard", csv,
      "{" + units_part + ", \"derive\": [{\"name\": \"v\", \"derivative\": {\"of\": \"pA\", \"order\": 1}, "
      "\"filter\": {\"type\": \"savitzky_golay\", \"window\": 5, \"order\": 2}}]}"));
  EXPECT_EQ(odd.find("v")->si_unit, "Pa/s");
  message = input_error_message([&] { odd.bind("v", "the friction fit"); });
  EXPECT_THAT(message, HasSubstr("needs a unit of m/s"));

  // More samples lost than the file has.
  message = input_error_message([&] {
    load_experiment(write_pair("too_short", csv,
                               "{\"derive\": [{\"name\": \"v\", \"derivative\": {\"of\": \"vir\", \"order\": 1}, "
                               "\"filter\": {\"type\": \"savitzky_golay\", \"window\": 51, \"order\": 2}}]}"));
  });
  EXPECT_THAT(message, HasSubstr("lose 25+25 samples at the ends"));
}

TEST(Derive, ConfigurationErrorsNameTheConfigurationKey) {
  const std::string text =
      "{\"model\": \"friction_force_balance\", \"experiments\": [\n"
      "  {\"path\": \"x.csv\",\n   \"derive\": [{\"name\": \"v\", \"derivative\": {\"of\": \"y\", \"order\": 1}}]}]}";
  const std::string message = input_error_message([&] { fit::parse_fit_config(text, "/tmp/derive_config.json"); });
  EXPECT_THAT(message, HasSubstr("/tmp/derive_config.json:3:"));
  EXPECT_THAT(message, HasSubstr("a derivative needs a \"filter\""));
}

TEST(Decimate, AntiAliasFilterKeepsTheBandAndRemovesWhatWouldAlias) {
  // 1 kHz, decimate 10 -> 100 Hz; filter -3 dB at 40 Hz. A 2 Hz sine passes (gain 1 - 1e-22);
  // 470 Hz (would alias to 30 Hz) is attenuated by the 16th-order pair to below 1e-13.
  std::string csv = "t,s,u\n";
  char line[120];
  for (int i = 0; i < 4001; ++i) {
    const double t = i / fs;
    std::snprintf(line, sizeof line, "%.17g,%.17g,%d\n", t, std::sin(wy * t) + 0.5 * std::sin(2 * pi * 470.0 * t),
                  (i / 250) % 2);
    csv += line;
  }
  const std::string path = write_pair("decimate", csv, R"({"noise": {"s": 0.1}, "decimate": 10})");
  const Experiment e = load_experiment(path);
  EXPECT_NEAR(e.sample_period, 0.01, 1e-12);
  ASSERT_EQ(e.processing.size(), 1u);
  const std::size_t lost = e.processing[0].dropped_start;
  EXPECT_GT(lost, 0u);
  for (std::size_t i = 1; i < e.size(); ++i) ASSERT_NEAR(e.time[i] - e.time[i - 1], 0.01, 1e-12);
  for (std::size_t i = 0; i < e.size(); ++i) {
    ASSERT_NEAR(e.find("s")->values[i], std::sin(wy * e.time[i]), 1e-6) << e.time[i];
  }
  // u (zero_order by default) is picked, not smoothed: still exactly 0 or 1.
  EXPECT_EQ(e.find("u")->hold, InputHold::zero_order);
  for (const double value : e.find("u")->values) ASSERT_TRUE(value == 0.0 || value == 1.0);
  // noise: white noise through the pair with -3 dB at 40 Hz of 500 Hz: about sqrt(2 * 40 / 1000)
  // (equivalent noise bandwidth slightly above the -3 dB point for a 16th-order response).
  const double ratio = e.find("s")->noise_std / 0.1;
  EXPECT_GT(ratio, std::sqrt(0.08) * 0.9);
  EXPECT_LT(ratio, std::sqrt(0.08) * 1.1);
}

}  // namespace
}  // namespace hydroid
