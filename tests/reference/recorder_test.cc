// The recorder on a rig with a closed-form answer: an integrator of the held (and delayed) command,
// whose output also passes the anti-alias filter. Checks: the zero-order hold (the sum of the held
// samples), the exact delay of the held staircase, the first-order filter's lag on a ramp, and
// the seeded noise (its standard deviation, the same draw for the same seed).

#include "tests/reference/recorder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace hydroid::reference {
namespace {

/// y' = u_held(t - D); outputs "y" and "ramp" (= t, for the filter).
class HeldIntegrator : public Plant {
 public:
  explicit HeldIntegrator(double delay) : delay_(delay) {}
  std::size_t state_size() const override { return 2; }
  std::vector<double> state_scales() const override { return {1.0, 1.0}; }
  std::vector<std::string> output_names() const override { return {"y", "ramp"}; }
  std::string command_name() const override { return "u"; }
  void derivatives(double, const double*, double* dy) const override {
    dy[0] = held_command(delay_);
    dy[1] = 1.0;
  }
  void outputs(double, const double* y, double* out) const override {
    out[0] = y[0];
    out[1] = y[1];
  }
  std::vector<double> rest_state() const override { return {0.0, 0.0}; }
  double command_delay() const override { return delay_; }
  double max_step() const override { return 1.0; }

 private:
  double delay_;
};

double command(double t) { return std::sin(7.0 * t) + 0.3 * std::cos(23.0 * t); }

RecordingOptions options(std::uint64_t seed = 1) {
  RecordingOptions o;
  o.duration = 1.0;
  o.rate = 100.0;
  o.filter_cutoff = 20.0;
  o.sensors = {{"y", 0.0, false}, {"ramp", 0.0, true}};
  o.seed = seed;
  return o;
}

TEST(Recorder, HeldCommandIsIntegratedSampleBySample) {
  HeldIntegrator rig(0.0);
  const Recording r = record(rig, command, options());
  ASSERT_EQ(r.time.size(), 101u);
  double sum = 0.0;
  for (std::size_t k = 0; k < r.time.size(); ++k) {
    EXPECT_NEAR(r.measured.at("y")[k], sum, 1e-12) << k;  // y(t_k) = sum_{j<k} u_j dt
    EXPECT_DOUBLE_EQ(r.command[k], command(r.time[k]));
    sum += r.command[k] * 0.01;
  }
}

// A delay of 1.5 samples: y(t_k) = sum_j u_j |[t_j + D, t_j+1 + D] ∩ [0, t_k]|, the command before
// the grid held at its first sample.
TEST(Recorder, DelayedHeldCommandIsShiftedExactly) {
  const double D = 0.015, dt = 0.01;
  HeldIntegrator rig(D);
  const Recording r = record(rig, command, options());
  for (std::size_t k = 0; k < r.time.size(); ++k) {
    const double t = r.time[k];
    double y = r.command[0] * std::min(D, t);  // before t0 + D: the first sample
    for (std::size_t j = 0; j < r.time.size(); ++j) {
      const double a = r.time[j] + D, b = r.time[j] + dt + D;
      y += r.command[j] * std::max(0.0, std::min(b, t) - std::max(a, std::max(D, 0.0)));
    }
    EXPECT_NEAR(r.measured.at("y")[k], y, 1e-12) << k;
  }
}

// A ramp through tau z' = t - z from z(0) = 0: z = t - tau (1 - exp(-t / tau)).
TEST(Recorder, AntiAliasFilterLagsARampByItsTimeConstant) {
  HeldIntegrator rig(0.0);
  const Recording r = record(rig, command, options());
  const double tau = 1.0 / (2.0 * M_PI * 20.0);
  for (std::size_t k = 0; k < r.time.size(); ++k) {
    const double t = r.time[k];
    EXPECT_NEAR(r.measured.at("ramp")[k], t - tau * (1.0 - std::exp(-t / tau)), 1e-9) << k;
    EXPECT_DOUBLE_EQ(r.exact.at("ramp")[k], t);
  }
}

TEST(Recorder, SeededNoiseHasItsStandardDeviation) {
  HeldIntegrator rig(0.0);
  RecordingOptions o = options(7);
  o.duration = 100.0;  // 10001 samples: the sample std is within 3 % of sigma (4 sigma of its scatter)
  o.sensors = {{"y", 0.5, false}};
  const Recording a = record(rig, command, o);
  const Recording b = record(rig, command, o);
  double sum = 0.0, sum2 = 0.0;
  const auto& m = a.measured.at("y");
  for (std::size_t k = 0; k < m.size(); ++k) {
    const double e = m[k] - a.exact.at("y")[k];
    sum += e;
    sum2 += e * e;
  }
  const double n = static_cast<double>(m.size());
  EXPECT_NEAR(std::sqrt(sum2 / n - (sum / n) * (sum / n)), 0.5, 0.03 * 0.5);
  EXPECT_NEAR(sum / n, 0.0, 4.0 * 0.5 / std::sqrt(n));
  EXPECT_EQ(a.measured.at("y"), b.measured.at("y"));
  EXPECT_DOUBLE_EQ(a.sigma.at("y"), 0.5);
}

}  // namespace
}  // namespace hydroid::reference
