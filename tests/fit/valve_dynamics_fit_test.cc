// Valve spool dynamics (natural frequency, damping, delay) from spool position against command.
//
// Truth path: the spool ODE of valve_dynamics.h integrated by a separate fine-step RK4 (h = 10 us,
// 200 steps per sample) on the CONTINUOUS command u(t - D) (smoothed steps, evaluated exactly at the
// delayed time), against the fit's RK4 with one 2 ms step per sample on the linearly interpolated,
// sampled command. Spool sensor: noise 0.003 and 12-bit quantisation (step 2/4096). |u| <= 0.7, so the
// end-stop gates are exactly 1 and the slew limit is off (report valve): the law is the linear
// second-order lag of paper eq. (16) in both paths.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "fit_test_support.h"
#include "ident/fit/fit_config.h"
#include "ident/fit/fit_engine.h"
#include "models/valve/valve_dynamics.h"

namespace hydroid::fit {
namespace {

using ::testing::HasSubstr;
using testing::add_signal;
using testing::make_experiment;

struct SpoolTruth {
  double wn = 40.5, zeta = 0.7, delay = 0.03;
};

/// Smoothed steps: level changes every 0.25 s with tanh ramps of 10 ms.
struct Command {
  std::vector<double> times, levels;
  double operator()(double t) const {
    double u = 0.0;
    for (std::size_t j = 0; j < times.size(); ++j)
      u += (levels[j] - (j == 0 ? 0.0 : levels[j - 1])) * 0.5 * (1.0 + std::tanh((t - times[j]) / 0.01));
    return u;
  }
};

Experiment spool_experiment(const std::string& label, const SpoolTruth& truth, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> level(-0.7, 0.7);
  Command u;
  for (double t = 0.1; t < 3.0; t += 0.25) {
    u.times.push_back(t);
    u.levels.push_back(level(rng));
  }
  const double dt = 2e-3, h = 1e-5;
  const std::vector<double> time = testing::uniform_time(3.0, dt);
  ValveDynamicsParams<double> p{truth.wn, truth.zeta, truth.delay, 1e3};
  const ValveDynamicsEffects effects{false, true};
  double x = u(-truth.delay), v = 0.0, t = 0.0;
  testing::Sensor sensor(seed + 100, 0.003, 2.0 / 4096.0);
  std::vector<double> xs, us;
  auto f = [&](double tt, double xx, double vv) {
    return valve_dynamics_derivative(u(tt - truth.delay), xx, vv, p, effects);
  };
  for (std::size_t k = 0; k < time.size(); ++k) {
    while (t < time[k] - 1e-12) {
      const auto k1 = f(t, x, v);
      const auto k2 = f(t + h / 2, x + h / 2 * k1.x_dot, v + h / 2 * k1.v_dot);
      const auto k3 = f(t + h / 2, x + h / 2 * k2.x_dot, v + h / 2 * k2.v_dot);
      const auto k4 = f(t + h, x + h * k3.x_dot, v + h * k3.v_dot);
      x += h / 6 * (k1.x_dot + 2 * k2.x_dot + 2 * k3.x_dot + k4.x_dot);
      v += h / 6 * (k1.v_dot + 2 * k2.v_dot + 2 * k3.v_dot + k4.v_dot);
      t += h;
    }
    xs.push_back(sensor(x));
    us.push_back(u(time[k]));
  }
  Experiment e = make_experiment(label, time);
  add_signal(e, "u", us);
  add_signal(e, "x", xs);
  return e;
}

// Upper bounds 150 rad/s and 2.5: the fastest eigenvalue wn (zeta + sqrt(zeta^2 - 1)) = 718 1/s
// keeps the fit's explicit 2 ms RK4 step stable (|lambda| h = 1.4 < 2.78) at every multistart point.
std::string spool_config(double wn, double zeta, double delay, const std::string& global) {
  return R"({"model": "valve_dynamics", "options": {"table": "report"},
    "experiments": ["step1.csv"], "validation": ["step2.csv"],
    "free": {"valve.natural_frequency": {"start": )" + std::to_string(wn) + R"(, "upper": 150},
             "valve.damping_ratio": {"start": )" + std::to_string(zeta) + R"(, "upper": 2.5},
             "valve.delay": {"start": )" + std::to_string(delay) + R"(, "lower": 0.0, "upper": 0.1}},
    "signals": {"x": {"sigma": 0.003}},
    "profile": {"points": 11, "refine_points": 11},
    "global": )" + global + "}";
}

FitJob spool_job(const std::string& text) {
  const SpoolTruth truth;
  return prepare_fit(parse_fit_config(text, "spool.json"), {spool_experiment("step1.csv", truth, 1)},
                     {spool_experiment("step2.csv", truth, 2)});
}

void expect_spool_recovered(const FitJob& job, const FitResult& r) {
  const SpoolTruth truth;
  // 4 sigma; and what 1500 samples at 0.003 noise resolve: sigma(wn) ~ 0.1 %, sigma(zeta) ~ 0.2 %,
  // sigma(D) ~ 0.1 ms. The allowances (1.5 %, 2 %, 1 ms) also cover the fit's own RK4 and
  // input-interpolation error at one 2 ms step per sample.
  testing::expect_recovered(job, r, "valve.natural_frequency", truth.wn, 4.0, 0.015);
  testing::expect_recovered(job, r, "valve.damping_ratio", truth.zeta, 4.0, 0.02);
  testing::expect_recovered(job, r, "valve.delay", truth.delay, 4.0, 1e-3 / truth.delay);
  std::vector<double> theta = job.values();
  theta[job.index("valve.natural_frequency")] = truth.wn;
  theta[job.index("valve.damping_ratio")] = truth.zeta;
  theta[job.index("valve.delay")] = truth.delay;
  EXPECT_LE(r.cost, evaluate_cost(job, theta));
  ASSERT_EQ(r.validation_quality.size(), 1u);
  // The spool moves over +-0.7 against 0.003 noise: fit % ~ 99; floor 97.
  EXPECT_GT(r.validation_quality[0].fit_percent, 97.0);
}

TEST(ValveDynamicsFit, RecoversFrequencyDampingAndProfiledDelay) {
  const FitJob job = spool_job(spool_config(35.0, 0.8, 0.02, R"({"method": "none"})"));
  const FitResult r = run_fit(job);
  testing::print_quality(job, r, "valve_dynamics");
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.profiled_parameter, "valve.delay");
  EXPECT_GE(r.profile.size(), 19u);  // 11 coarse + 11 fine - 3 shared + the parabola vertex
  expect_spool_recovered(job, r);
}

TEST(ValveDynamicsFit, PoorStartConvergesWithMultistart) {
  // Every parameter a factor of 3 off (delay 0.09 s of 0.03 s, within [0, 0.1]).
  const FitJob job = spool_job(spool_config(3 * 40.5, 3 * 0.7, 0.09, R"({"method": "multistart", "starts": 6})"));
  const FitResult r = run_fit(job);
  testing::print_quality(job, r, "valve_dynamics_poor_start");
  ASSERT_TRUE(r.success) << r.message;
  expect_spool_recovered(job, r);
}

TEST(ValveDynamicsFit, MissingCommandIsNamed) {
  Experiment e = spool_experiment("step1.csv", SpoolTruth{}, 1);
  e.signals.erase(e.signals.begin());  // drop u
  try {
    prepare_fit(parse_fit_config(spool_config(40, 0.7, 0.03, R"({"method": "none"})"), "spool.json"), {e}, {});
    FAIL();
  } catch (const InputError& err) {
    EXPECT_THAT(err.what(), HasSubstr("lacks signal u"));
  }
}

}  // namespace
}  // namespace hydroid::fit
