// Tests of ident/control/ziegler_nichols.h and ident/control/boom_step.h: oscillation measure on
// known signals, the ultimate gain of an analytic loop, and the boom's critical gains.

#include "ident/control/ziegler_nichols.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <string>
#include <vector>

#include "ident/control/boom_step.h"
#include "models/systems/boom.h"

namespace hydroid {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(Oscillation, SineIsSustainedDecayingIsNot) {
  std::vector<double> t, sine, decaying, flat;
  for (int k = 0; k <= 10000; ++k) {
    t.push_back(k * 1e-3);
    sine.push_back(2.0 + 0.5 * std::sin(2.0 * M_PI * t.back() / 0.5));
    decaying.push_back(std::exp(-t.back()) * std::sin(2.0 * M_PI * t.back() / 0.5));
    flat.push_back(1.0);
  }
  OscillationOptions o;
  o.amplitude_threshold = 0.01;
  const OscillationMeasure s = measure_oscillation(t, sine, 0.0, o);
  EXPECT_TRUE(s.sustained);
  EXPECT_NEAR(s.amplitude, 0.5, 1e-4);       // sampled at 1 ms: peak error 0.5 (1 - cos(pi 2e-3/0.5)) ~ 4e-5
  EXPECT_NEAR(s.period, 0.5, 1e-3);          // 20 crossings in 5 s, interpolated
  EXPECT_GE(s.crossings, 19);
  // exp(-t): late amplitude e^-(8.3) << early e^-(5): decaying, and below the threshold.
  EXPECT_FALSE(measure_oscillation(t, decaying, 0.0, o).sustained);
  const OscillationMeasure f = measure_oscillation(t, flat, 0.0, o);
  EXPECT_FALSE(f.sustained);
  EXPECT_EQ(f.crossings, 0);
  EXPECT_EQ(f.amplitude, 0.0);
}

TEST(ZieglerNichols, OptionsAreValidated) {
  ZieglerNicholsOptions z;
  EXPECT_THAT(z.Validate(), ::testing::HasSubstr("amplitude_threshold"));  // no threshold given
  z.oscillation.amplitude_threshold = 1e-3;
  EXPECT_EQ(z.Validate(), "");
  z.gain_sign = 0.5;
  EXPECT_THAT(z.Validate(), ::testing::HasSubstr("gain_sign"));
  const ZieglerNicholsResult r = find_critical_gain([](double, std::vector<double>*, std::vector<double>*) { return true; },
                                                    0.0, z);
  EXPECT_FALSE(r.found);
  EXPECT_THAT(r.message, ::testing::HasSubstr("gain_sign"));
}

// Loop K / (s (1 + s/a)^2): phase -180 deg at w = a, |G(ja)| = K / (2a), so K_crit = 2a and the
// period is 2 pi / a. a = 10: K_crit = 20, period 0.6283 s. RK4 at 1 ms (|lambda| h <~ 0.03: the
// numerical damping shifts K_crit by far less than the 1 % bracket).
TEST(ZieglerNichols, UltimateGainOfAnalyticLoop) {
  const double a = 10.0;
  auto simulate = [a](double K, std::vector<double>* t, std::vector<double>* y) {
    const double h = 1e-3;
    double x1 = 0.0, x2 = 0.0, out = 0.0;
    t->clear();
    y->clear();
    auto f = [&](double r, const double* s, double* ds) {
      const double u = K * (r - s[2]);
      ds[0] = a * (u - s[0]);
      ds[1] = a * (s[0] - s[1]);
      ds[2] = s[1];
    };
    for (int k = 0; k <= 30000; ++k) {
      const double time = k * h;
      t->push_back(time);
      y->push_back(out);
      const double r = time < 0.5 ? 0.0 : 1.0;
      double s[3] = {x1, x2, out}, k1[3], k2[3], k3[3], k4[3], tmp[3];
      f(r, s, k1);
      for (int i = 0; i < 3; ++i) tmp[i] = s[i] + 0.5 * h * k1[i];
      f(r, tmp, k2);
      for (int i = 0; i < 3; ++i) tmp[i] = s[i] + 0.5 * h * k2[i];
      f(r, tmp, k3);
      for (int i = 0; i < 3; ++i) tmp[i] = s[i] + h * k3[i];
      f(r, tmp, k4);
      x1 += h / 6.0 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
      x2 += h / 6.0 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
      out += h / 6.0 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2]);
      if (!std::isfinite(out) || std::abs(out) > 1e6) return false;
    }
    return true;
  };
  ZieglerNicholsOptions z;
  z.initial_gain = 3.0;
  z.relative_tolerance = 0.005;
  z.oscillation.amplitude_threshold = 1e-3;
  z.oscillation.min_ratio = 1.0;  // linear loop: sustained = not decaying
  const ZieglerNicholsResult r = find_critical_gain(simulate, 0.5, z);
  ASSERT_TRUE(r.found) << r.message;
  // Near K_crit the decay (or growth) per period is small, so "not decaying over the 15 s tail" (24
  // periods) separates gains only to about a percent: the bracket lands within 2 % of 2a.
  EXPECT_NEAR(r.critical_gain, 2.0 * a, 0.02 * 2.0 * a);
  EXPECT_NEAR(r.period, 2.0 * M_PI / a, 0.02 * 2.0 * M_PI / a);
  EXPECT_DOUBLE_EQ(r.recommended_gain, 0.5 * r.critical_gain);
  EXPECT_LT(r.stable_gain, r.critical_gain);
  EXPECT_GE(r.stable_gain, (1.0 - 0.005) * r.critical_gain - 1e-12);
}

// The report's tuning on the boom: steps -50 -> -115 deg and back. The report found -0.2804 /deg and
// -0.525 /deg (units read as per degree); the assumed geometry and valve sizes here give the same
// order of magnitude, so the test asserts a plausible band and the Ziegler-Nichols property:
// 0.5 Kcrit settles, 1.3 Kcrit oscillates.
TEST(ZieglerNichols, BoomCriticalGainsBothDirections) {
  const SystemDeclaration& d = BoomSystem::declaration();
  std::vector<double> params;
  for (const auto& row : d.parameters) params.push_back(row.default_value);
  EffectSet effects;
  for (const auto& info : d.effects) effects.set(info.effect);
  double recommended[2] = {0.0, 0.0};
  for (int direction = 0; direction < 2; ++direction) {
    BoomStepOptions step;
    step.from = (direction == 0 ? -50.0 : -115.0) * kDeg;
    step.to = (direction == 0 ? -115.0 : -50.0) * kDeg;
    ZieglerNicholsOptions z;
    z.initial_gain = 8.0;
    z.gain_sign = -1.0;
    z.relative_tolerance = 0.02;
    z.oscillation.amplitude_threshold = 0.2 * kDeg;
    auto simulate = [&](double gain, std::vector<double>* t, std::vector<double>* theta) {
      std::string message;
      return simulate_boom_step(params, effects, gain, step, t, theta, &message);
    };
    const ZieglerNicholsResult r = find_critical_gain(simulate, step.t_step, z);
    ASSERT_TRUE(r.found) << r.message;
    std::printf("boom step %d: Kcrit %.3f 1/rad (%.4f 1/deg), period %.3f s\n", direction, r.critical_gain,
                r.critical_gain * kDeg, r.period);
    EXPECT_LT(r.critical_gain, -10.0);   // |Kcrit| between 0.17 and 1.7 per degree
    EXPECT_GT(r.critical_gain, -100.0);
    EXPECT_GT(r.period, 0.1);
    EXPECT_LT(r.period, 1.0);
    recommended[direction] = r.recommended_gain;
    std::vector<double> t, theta;
    OscillationOptions o = z.oscillation;
    ASSERT_TRUE(simulate(r.recommended_gain, &t, &theta));
    EXPECT_FALSE(measure_oscillation(t, theta, step.t_step, o).sustained);
    EXPECT_NEAR(theta.back(), step.to, 1.0 * kDeg);  // settled near the reference
    const bool ok = simulate(1.3 * r.critical_gain, &t, &theta);
    EXPECT_TRUE(!ok || measure_oscillation(t, theta, step.t_step, o).sustained);
  }
  EXPECT_NE(recommended[0], recommended[1]);
}

TEST(BoomStep, RejectsBadOptions) {
  BoomStepOptions step;
  step.duration = 0.1;  // < t_step
  EXPECT_THAT(step.Validate(), ::testing::HasSubstr("duration"));
  std::vector<double> t, theta;
  std::string message;
  EXPECT_FALSE(simulate_boom_step({1.0, 2.0}, EffectSet{}, -8.0, BoomStepOptions{}, &t, &theta, &message));
  EXPECT_THAT(message, ::testing::HasSubstr("parameter vector"));
}

TEST(TuneCommand, PrintsCriticalAndRecommendedGains) {
  const std::string out_path = ::testing::TempDir() + "/hydroid_tune_out.txt";
  const std::string command = std::string(HYDROID_BINARY) + " tune --duration 8 --tolerance 0.05 > " + out_path + " 2>&1";
  const int status = std::system(command.c_str());
  std::FILE* f = std::fopen(out_path.c_str(), "r");
  ASSERT_NE(f, nullptr);
  std::string text;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, f)) text += buffer;
  std::fclose(f);
  EXPECT_EQ(status, 0) << text;
  // One row per direction: critical gain [1/rad] and the recommended half of it. The report's
  // boom oscillates at |Kcrit| of a few tens of 1/rad; the 5 % bracket tolerance bounds the rows.
  const std::regex row(R"((-?[0-9.]+) -> +(-?[0-9.]+) +(-[0-9.]+) +(-[0-9.]+) +([0-9.]+) +(-[0-9.]+))");
  std::vector<double> critical;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), row); it != std::sregex_iterator(); ++it) {
    const double kcrit = std::stod((*it)[3]);
    const double recommended = std::stod((*it)[6]);
    EXPECT_NEAR(recommended, 0.5 * kcrit, 1e-3) << it->str();
    EXPECT_GT(std::stod((*it)[5]), 0.05) << "oscillation period [s]";
    critical.push_back(kcrit);
  }
  ASSERT_EQ(critical.size(), 2u) << text;
  for (double k : critical) {
    EXPECT_LT(k, -10.0);
    EXPECT_GT(k, -100.0);
  }
  const double smaller = std::max(critical[0], critical[1]);  // smaller magnitude (both negative)
  const std::regex final_line(R"(controller\.proportional_gain = (-[0-9.]+) 1/rad)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, final_line)) << text;
  EXPECT_NEAR(std::stod(m[1]), 0.5 * smaller, 1e-3);
  // A parameter file of another model is refused with exit code 2.
  const std::string bad = ::testing::TempDir() + "/hydroid_tune_bad.json";
  std::FILE* g = std::fopen(bad.c_str(), "w");
  ASSERT_NE(g, nullptr);
  std::fputs("{\"hydroid_parameter_file\": 1, \"model\": \"actuator\", \"parameters\": {}}\n", g);
  std::fclose(g);
  const int bad_status = std::system((std::string(HYDROID_BINARY) + " tune " + bad + " > /dev/null 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(bad_status), 2);
}

}  // namespace
}  // namespace hydroid
