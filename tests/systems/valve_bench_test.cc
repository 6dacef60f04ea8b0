// Tests of the valve_bench system (models/systems/valve_bench.h).
#include "models/systems/valve_bench.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "models/system/rk4.h"

namespace hydroid {
namespace {

using VB = ValveBenchSystem;

std::vector<double> defaults() {
  std::vector<double> p;
  for (const ParameterInfo& row : VB::declaration().parameters) p.push_back(row.default_value);
  return p;
}

struct BenchRun {
  std::vector<double> time;
  InputTable table;
};

// u steps from 0 to u1 at t_step; constant pressures pS, pT, pA, pB.
BenchRun step_run(double u1, double t_step, double pS, double pT, double pA, double pB) {
  BenchRun r;
  std::vector<double> u;
  for (int k = 0; k <= 1000; ++k) {
    r.time.push_back(k * 1e-3);
    u.push_back(k * 1e-3 >= t_step ? u1 : 0.0);
  }
  r.table = InputTable({"u", "pS", "pT", "pA", "pB"}, r.time, {u, {pS}, {pT}, {pA}, {pB}});
  EXPECT_EQ(r.table.Finalize(), "");
  return r;
}

Trajectory<double> simulate(const VB& sys, const std::vector<double>& p, const BenchRun& run) {
  Trajectory<double> out;
  Rk4Options o;
  o.max_step = 1e-4;  // |lambda| h = 40.5 * 2 * 1e-4 << 1: RK4 error far below the tolerances used
  const SimulationStatus st = simulate_rk4(sys, p.data(), InputSource<double>(run.table), run.time, o, &out);
  EXPECT_TRUE(st.ok) << st.message;
  return out;
}

TEST(ValveBench, DeclarationIsValid) {
  static_assert(check_system<VB>());
  EXPECT_EQ(VB::declaration().Validate(), "");
  EXPECT_EQ(VB::declaration().parameters.size(), static_cast<std::size_t>(VB::kParameters));
  EXPECT_EQ(VB::declaration().parameter_index("valve.nominal_flow_BT"), static_cast<std::size_t>(VB::kQnBT));
  EXPECT_EQ(VB::declaration().parameter_index("valve.delay"), static_cast<std::size_t>(VB::kDelay));
}

TEST(ValveBench, StepResponseIsDelayedAndSettles) {
  const VB sys(EffectSet{Effect::transport_delay});
  const std::vector<double> p = defaults();  // D = 0.03 s, wn = 40.5 rad/s, zeta = 0.989
  const Trajectory<double> out = simulate(sys, p, step_run(0.5, 0.1, 1e7, 1e5, 5e6, 5e6));
  // Before t_step + D the spool has not moved (exact delay; sample 125 = 0.125 s < 0.13 s).
  EXPECT_NEAR(out.output(125, VB::kOutX), 0.0, 1e-12);
  // Moved after the delay.
  EXPECT_GT(out.output(160, VB::kOutX), 0.05);
  // Settled: 0.87 s after the delayed step the lag's envelope exp(-zeta wn t) is ~1e-15.
  EXPECT_NEAR(out.output(1000, VB::kOutX), 0.5, 1e-5);  // + saturation corner error ~3e-7
}

TEST(ValveBench, NoDelayWhenEffectOff) {
  const VB sys(EffectSet{});
  const Trajectory<double> out = simulate(sys, defaults(), step_run(0.5, 0.1, 1e7, 1e5, 5e6, 5e6));
  EXPECT_GT(out.output(125, VB::kOutX), 0.05);  // 25 ms after the step, undelayed
}

TEST(ValveBench, FullOpeningFlowIsNominalAtNominalPressureDrop) {
  // Spool held at x = 1 (initial state at u = 1), leakage off: qA = Qn_PA ssqrt(dpn)/sqrt(dpn),
  // within the signed_sqrt regularisation error 0.25 (dp_t/dpn)^2 = 1e-4 relative.
  const VB sys(EffectSet{});
  std::vector<double> p = defaults();
  p[VB::kQnPA] = 5e-4;
  p[VB::kQnBT] = 7e-4;
  BenchRun r = step_run(1.0, 0.0, 1.0e7, 1.0e5, 1.0e7 - 5e5, 1.0e5 + 5e5);
  const Trajectory<double> out = simulate(sys, p, r);
  EXPECT_NEAR(out.output(500, VB::kOutX), 1.0, 1e-3);  // saturation corner error <= 5e-4
  EXPECT_NEAR(out.output(500, VB::kOutQA), 5e-4, 5e-4 * 2e-3);
  EXPECT_NEAR(out.output(500, VB::kOutQB), -7e-4, 7e-4 * 2e-3);  // B -> T: out of the bench line B
}

TEST(ValveBench, NullLeakageFlowsAtClosedSpool) {
  // x = 0: with leakage on, flows through the leakage openings; off: (nearly) none.
  const BenchRun r = step_run(0.0, 0.0, 1.0e7, 1.0e5, 5.0e6, 5.0e6);
  const Trajectory<double> on = simulate(VB(EffectSet{Effect::valve_null_leakage}), defaults(), r);
  const Trajectory<double> off = simulate(VB(EffectSet{}), defaults(), r);
  EXPECT_GT(std::abs(on.output(500, VB::kOutQA)), 1e-7);
  EXPECT_LT(std::abs(off.output(500, VB::kOutQA)), 0.1 * std::abs(on.output(500, VB::kOutQA)));
}

TEST(ValveBench, InstantiatesWithJet) {
  using J = ceres::Jet<double, VB::kParameters>;
  const VB sys(EffectSet{Effect::transport_delay, Effect::valve_null_leakage});
  const BenchRun r = step_run(0.5, 0.1, 1e7, 1e5, 5e6, 5e6);
  std::vector<J> p;
  for (double v : defaults()) p.emplace_back(v, static_cast<int>(p.size()));
  const InputSource<J> in(r.table);
  J s[VB::kStates] = {J(0.2), J(1.0)};
  J ds[VB::kStates], out[VB::kOutputs];
  sys.derivatives(J(0.2), s, p.data(), in, ds);
  sys.outputs(J(0.2), s, p.data(), in, out);
  // dv/dt = wn^2 (u_d - x) - 2 zeta wn v; d(dv/dt)/d wn = 2 wn (u_d - x) - 2 zeta v at u_d = 0.5.
  const double wn = 40.5, zeta = 0.989;
  EXPECT_NEAR(ds[1].a, wn * wn * (0.5 - 0.2) - 2 * zeta * wn, 1e-3);
  // Tolerances: the smooth command saturation lowers u_d = 0.5 by ~3.3e-7 (corner 1e-3), i.e.
  // wn^2 * 3.3e-7 = 5e-4 in dv/dt and 2 wn * 3.3e-7 = 2.7e-5 in its wn derivative.
  EXPECT_NEAR(ds[1].v[VB::kWn], 2 * wn * (0.5 - 0.2) - 2 * zeta, 1e-4);
  EXPECT_TRUE(std::isfinite(out[VB::kOutQA].a));
  EXPECT_GT(out[VB::kOutQA].v[VB::kQnPA], 0.0);
}

}  // namespace
}  // namespace hydroid
