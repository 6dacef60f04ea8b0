// Reference integrator (Rosenbrock, Jet Jacobian) and default RK4 step choice, on the analytic
// oscillator and on the stiff oil column (fast pressure mode -1e5 1/s next to a 10 rad/s mechanics).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <vector>

#include "ident/simulation/rosenbrock.h"
#include "ident/simulation/step_choice.h"
#include "ident/simulation/system_jacobian.h"
#include "models/system/rk4.h"
#include "tests/simulation/toy_systems.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;
using testing::OilColumn;
using testing::Oscillator;

std::vector<double> uniform_times(double t_end, double dt) {
  std::vector<double> t;
  const int n = static_cast<int>(std::lround(t_end / dt));
  for (int k = 0; k <= n; ++k) t.push_back(k * dt);
  return t;
}

template <typename S>
std::vector<double> defaults() {
  std::vector<double> p;
  for (const auto& info : S::declaration().parameters) p.push_back(info.default_value);
  return p;
}

// x(t) = x_eq + exp(A t)(x0 - x_eq) for a linear system with constant input, via the eigen-
// decomposition of A (independent of both integrators).
std::vector<double> linear_response(const Eigen::MatrixXd& a, const Eigen::VectorXd& x_eq, const Eigen::VectorXd& x0,
                                    double t) {
  Eigen::EigenSolver<Eigen::MatrixXd> solver(a);
  const Eigen::MatrixXcd v = solver.eigenvectors();
  Eigen::VectorXcd exp_lt = (solver.eigenvalues() * t).array().exp();
  const Eigen::VectorXcd d = (x0 - x_eq).cast<std::complex<double>>();
  const Eigen::VectorXcd x = v * exp_lt.asDiagonal() * v.inverse() * d;
  std::vector<double> out(x.size());
  for (int i = 0; i < x.size(); ++i) out[i] = x_eq(i) + x(i).real();
  return out;
}

TEST(SystemJacobian, MatchesFiniteDifferencesIncludingTheTimeDerivative) {
  std::vector<double> p = defaults<Oscillator>();
  p[Oscillator::kDelay] = 1.3e-3;
  InputTable table({"F"}, {0.0, 0.01, 0.02}, {{0.0, 50.0, 20.0}});
  ASSERT_EQ(table.Finalize(), "");
  const Oscillator sys(EffectSet{Effect::transport_delay});
  const double x[2] = {1e-3, 0.2};
  Eigen::MatrixXd j;
  Eigen::VectorXd dfdt;
  system_jacobian(sys, 0.0071, x, p.data(), table, &j, &dfdt);
  EXPECT_NEAR(j(0, 0), 0.0, 1e-15);
  EXPECT_NEAR(j(0, 1), 1.0, 1e-15);
  EXPECT_NEAR(j(1, 0), -1e4 / 10.0, 1e-12);
  EXPECT_NEAR(j(1, 1), -50.0 / 10.0, 1e-12);
  // dF/dt = 5000 N/s on the first segment -> d a / dt = 500 m/s^3.
  EXPECT_NEAR(dfdt(0), 0.0, 1e-15);
  EXPECT_NEAR(dfdt(1), 500.0, 1e-9);
}

TEST(StepChoice, FindsTheFastEigenvalueOfTheStiffColumnAndAStableDivisorStep) {
  const std::vector<double> p = defaults<OilColumn>();
  const std::vector<double> time = uniform_times(0.5, 1e-3);
  InputTable table({"qA"}, time, {{0.1}});
  ASSERT_EQ(table.Finalize(), "");
  const StepChoice choice = choose_rk4_step(OilColumn(EffectSet{}), p.data(), table, 1e-3);
  // Fast pressure mode ~ -(B/V) K_l = -1e5 1/s (the coupling to the mechanics shifts it by
  // (B/V) A^2 / (m (B/V) K_l) ~ 1e-3 relative).
  EXPECT_NEAR(choice.fastest_eigenvalue.real(), -1e5, 1e2);
  EXPECT_NEAR(choice.fastest_eigenvalue.imag(), 0.0, 1e-6);
  EXPECT_NEAR(choice.stable_step, 2.0 / 1e5, 1e-8);
  EXPECT_EQ(choice.substeps, 50);
  EXPECT_DOUBLE_EQ(choice.step, 1e-3 / 50);
  ASSERT_EQ(choice.eigenvalues.size(), 3u);
}

TEST(StepChoice, OscillatorNeedsNoSubstepAtKilohertzSampling) {
  const std::vector<double> p = defaults<Oscillator>();
  InputTable table({"F"}, {0.0, 1.0}, {{0.0}});
  ASSERT_EQ(table.Finalize(), "");
  const StepChoice choice = choose_rk4_step(Oscillator(EffectSet{}), p.data(), table, 1e-3);
  EXPECT_NEAR(std::abs(choice.fastest_eigenvalue), std::sqrt(1e3), 1e-9);  // |lambda| = w_n
  EXPECT_EQ(choice.substeps, 1);
  StepChoiceOptions options;
  options.max_step = 0.3e-3;
  EXPECT_EQ(choose_rk4_step(Oscillator(EffectSet{}), p.data(), table, 1e-3, options).substeps, 4);
  options.stability_limit = 3.0;
  EXPECT_THAT(options.Validate(), HasSubstr("stability_limit"));
}

TEST(Rosenbrock, FreeOscillationMatchesAnalyticSolution) {
  // Tolerances 1e-8 on x/scale per step; the global error over 5 periods stays below 1e-6 x0
  // (1e-8 m) -- 100x the per-step tolerance for error accumulation over ~1000 steps.
  const std::vector<double> p = defaults<Oscillator>();
  const std::vector<double> time = uniform_times(1.0, 1e-3);
  InputTable table({"F"}, time, {{0.0}});
  ASSERT_EQ(table.Finalize(), "");
  const double x0[2] = {0.01, 0.0};
  Trajectory<double> out;
  const SimulationStatus status =
      simulate_rosenbrock(Oscillator(EffectSet{}), p.data(), table, time, RosenbrockOptions{}, &out, x0);
  ASSERT_TRUE(status.ok) << status.message;
  ASSERT_EQ(out.samples(), time.size());
  const double w = std::sqrt(1e3), zeta = 50.0 / (2.0 * std::sqrt(1e5)), wd = w * std::sqrt(1.0 - zeta * zeta);
  double error = 0.0;
  for (std::size_t k = 0; k < time.size(); ++k) {
    const double t = time[k];
    const double exact = std::exp(-zeta * w * t) * (0.01 * std::cos(wd * t) + zeta * w * 0.01 / wd * std::sin(wd * t));
    error = std::max(error, std::abs(out.output(k, 0) - exact));
  }
  EXPECT_LT(error, 1e-8);
  EXPECT_GT(status.steps, 10u);
}

class StiffColumn : public ::testing::Test {
 protected:
  void SetUp() override {
    p = defaults<OilColumn>();
    time = uniform_times(1.0, 1e-3);
    table = InputTable({"qA"}, time, {{q}});
    ASSERT_EQ(table.Finalize(), "");
    // Linearisation is exact (linear system): A from the Jacobian, x_eq from the equilibrium.
    Eigen::MatrixXd a;
    const double zero[3] = {0.0, 0.0, 0.0};
    system_jacobian(OilColumn(EffectSet{}), 0.0, zero, p.data(), table, &a);
    Eigen::VectorXd x_eq(3);
    OilColumn(EffectSet{}).initial_state(0.0, p.data(), InputSource<double>(table), x_eq.data());
    for (double t : time) exact.push_back(linear_response(a, x_eq, Eigen::VectorXd::Zero(3), t));
  }
  // max over samples and states of |x - exact| / scale
  double scaled_error(const Trajectory<double>& out) const {
    double e = 0.0;
    for (std::size_t k = 0; k < out.samples(); ++k)
      for (std::size_t i = 0; i < 3; ++i)
        e = std::max(e, std::abs(out.output(k, i) - exact[k][i]) / OilColumn::declaration().states[i].scale);
    return e;
  }

  const double q = 0.1;  // m^3/s: equilibrium pA = q / K_l = 1e6 Pa, x = A pA / k = 1e-2 m (toy numbers)
  const double zero_state[3] = {0.0, 0.0, 0.0};
  std::vector<double> p, time;
  InputTable table;
  std::vector<std::vector<double>> exact;
};

TEST_F(StiffColumn, RosenbrockMatchesTheAnalyticSolution) {
  Trajectory<double> out;
  const SimulationStatus status =
      simulate_rosenbrock(OilColumn(EffectSet{}), p.data(), table, time, RosenbrockOptions{}, &out, zero_state);
  ASSERT_TRUE(status.ok) << status.message;
  ASSERT_EQ(out.samples(), time.size());
  EXPECT_LT(scaled_error(out), 1e-6);  // per-step tolerance 1e-8 (scaled), 100x for accumulation
  EXPECT_NEAR(out.output(time.size() - 1, 0), exact.back()[0], 1.0);  // 1 Pa of 1e6
  // An L-stable method is not limited by the 1e5 1/s mode: far fewer steps than RK4's 50000.
  EXPECT_LT(status.steps, 5000u);
}

TEST_F(StiffColumn, DefaultStepKeepsRk4StableAndAgreesWithRosenbrock) {
  const OilColumn sys(EffectSet{});
  const StepChoice choice = choose_rk4_step(sys, p.data(), table, 1e-3, {}, zero_state);
  Rk4Options options;
  options.max_step = choice.step;
  Trajectory<double> rk4;
  const SimulationStatus status =
      simulate_rk4(sys, p.data(), InputSource<double>(table), time, options, &rk4, zero_state);
  ASSERT_TRUE(status.ok) << status.message;
  EXPECT_EQ(status.steps, 50u * (time.size() - 1));
  // The fast mode is damped wrongly by RK4 at |lambda| h = 2 (R = 1/3 per step instead of e^-2),
  // but it has decayed below 1e-9 of its start after 20 steps (0.4 ms); the slow mode has w h = 2e-4.
  EXPECT_LT(scaled_error(rk4), 1e-6);

  Trajectory<double> reference;
  ASSERT_TRUE(simulate_rosenbrock(sys, p.data(), table, time, RosenbrockOptions{}, &reference, zero_state).ok);
  double difference = 0.0;
  for (std::size_t k = 1; k < time.size(); ++k)
    for (std::size_t i = 0; i < 3; ++i)
      difference = std::max(difference, std::abs(rk4.output(k, i) - reference.output(k, i)) /
                                            OilColumn::declaration().states[i].scale);
  EXPECT_LT(difference, 2e-6);
}

TEST_F(StiffColumn, OneRk4StepPerSampleIsUnstableAndTheGuardSaysSo) {
  // |lambda| h = 1e5 x 1e-3 = 100, far outside RK4's region: the guard must stop it, naming a state.
  Trajectory<double> out;
  const SimulationStatus status =
      simulate_rk4(OilColumn(EffectSet{}), p.data(), InputSource<double>(table), time, {}, &out, zero_state);
  ASSERT_FALSE(status.ok);
  EXPECT_THAT(status.message, HasSubstr("diverged"));
  EXPECT_FALSE(status.state.empty());
  EXPECT_LT(status.time, 0.02);  // growth ~ R(-100) ~ 4e6 per step: a handful of steps
  for (double y : out.outputs) EXPECT_TRUE(std::isfinite(y));
}

TEST(Rosenbrock, DivergenceGuardOnAnUnstableParameter) {
  std::vector<double> p = defaults<Oscillator>();
  p[Oscillator::kDamping] = -2000.0;
  const std::vector<double> time = uniform_times(5.0, 1e-3);
  InputTable table({"F"}, time, {{0.0}});
  ASSERT_EQ(table.Finalize(), "");
  const double x0[2] = {0.01, 0.0};
  Trajectory<double> out;
  const SimulationStatus status =
      simulate_rosenbrock(Oscillator(EffectSet{}), p.data(), table, time, RosenbrockOptions{}, &out, x0);
  ASSERT_FALSE(status.ok);
  EXPECT_THAT(status.message, HasSubstr("diverged"));
  EXPECT_GT(status.time, 0.05);
  EXPECT_LT(status.time, 0.3);
}

}  // namespace
}  // namespace hydroid
