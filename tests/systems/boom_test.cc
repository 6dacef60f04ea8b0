// Tests of models/systems/boom.h: declaration, consistent initial state (static equilibrium, no
// start-up transient), sign conventions, effects, closed-loop steps of the report, Jet derivatives.

#include "models/systems/boom.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "models/system/rk4.h"
#include "tests/support/derivative_check.h"

namespace hydroid {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::vector<double> default_parameters() {
  std::vector<double> p;
  for (const auto& row : BoomSystem::declaration().parameters) p.push_back(row.default_value);
  return p;
}

EffectSet all_effects() {
  EffectSet e;
  for (const auto& info : BoomSystem::declaration().effects) e.set(info.effect);
  return e;
}

std::size_t param(const std::string& name) { return BoomSystem::declaration().parameter_index(name); }
std::size_t output(const std::string& name) { return BoomSystem::declaration().output_index(name); }

std::vector<double> time_grid(double duration, double dt) {
  std::vector<double> t;
  const int n = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k <= n; ++k) t.push_back(k * dt);
  return t;
}

/// Inputs: u(t) and theta_ref(t) as given per sample, constant pS = 20 MPa and pT = 0.
InputTable make_inputs(const std::vector<double>& t, std::vector<double> u, std::vector<double> ref,
                       double pS = 20e6) {
  InputTable table({"u", "theta_ref", "pS", "pT"}, t, {std::move(u), std::move(ref), {pS}, {0.0}});
  const std::string problem = table.Finalize();
  EXPECT_EQ(problem, "");
  return table;
}

Trajectory<double> run(const BoomSystem& sys, const std::vector<double>& p, const InputTable& in,
                       const std::vector<double>& t, double step = 1e-4) {
  Rk4Options options;
  options.max_step = step;
  options.record_states = true;
  Trajectory<double> out;
  const SimulationStatus status = simulate_rk4(sys, p.data(), InputSource<double>(in), t, options, &out);
  EXPECT_TRUE(status.ok) << status.message;
  return out;
}

TEST(Boom, DeclarationIsConsistent) {
  const SystemDeclaration& d = BoomSystem::declaration();
  EXPECT_EQ(d.Validate(), "");
  EXPECT_EQ(d.name, "boom");
  EXPECT_EQ(d.states.size(), static_cast<std::size_t>(BoomSystem::kStates));
  EXPECT_EQ(d.outputs.size(), static_cast<std::size_t>(BoomSystem::kOutputs));
  EXPECT_EQ(d.state_index("pA"), static_cast<std::size_t>(BoomSystem::kPA));
  EXPECT_EQ(d.state_index("theta"), static_cast<std::size_t>(BoomSystem::kTheta));
  EXPECT_EQ(d.input_index("theta_ref"), static_cast<std::size_t>(BoomSystem::kInThetaRef));
  EXPECT_EQ(d.output_index("theta"), static_cast<std::size_t>(BoomSystem::kOutTheta));
  for (const char* e : {"transport_delay", "valve_null_leakage", "coulomb_friction", "stribeck_friction",
                        "viscous_friction", "hose_compliance", "internal_leakage", "pressure_losses",
                        "supply_pressure_drop"}) {
    EXPECT_TRUE(d.supports(*effect_from_name(e))) << e;
  }
  EXPECT_FALSE(d.supports(Effect::slew_rate_limit));
  EXPECT_FALSE(d.supports(Effect::mount_compliance));
  EXPECT_EQ(d.mode("").name, "open_loop");
  EXPECT_EQ(d.mode("closed_loop").inputs, (std::vector<std::string>{"theta_ref", "pS", "pT"}));
  // Report values reach the declaration through the component tables.
  EXPECT_DOUBLE_EQ(d.parameters[param("valve.delay")].default_value, 0.03);
  EXPECT_DOUBLE_EQ(d.parameters[param("valve.natural_frequency")].default_value, 40.5);
  EXPECT_DOUBLE_EQ(d.parameters[param("valve.damping_ratio")].default_value, 0.989);
  EXPECT_DOUBLE_EQ(d.parameters[param("valve.null_leakage_PA")].default_value, 5.86e-4);
  EXPECT_THROW(BoomSystem(EffectSet{}, "sideways"), std::out_of_range);
  EXPECT_TRUE(BoomSystem(EffectSet{}, "closed_loop").closed_loop());
}

struct EquilibriumCase {
  const char* name;
  bool closed_loop;
  bool all;            // all effects, or none
  double angle_deg;    // open loop: arm.initial_angle; closed loop: theta_ref
  double pS;
};

class BoomEquilibrium : public ::testing::TestWithParam<EquilibriumCase> {};

// The initial state is a static equilibrium: every state derivative vanishes (theta excepted in open
// loop, where the arm creeps at a constant rate through the leaking valve), so a simulation with
// constant inputs shows no start-up transient.
TEST_P(BoomEquilibrium, InitialStateHasNoTransient) {
  const EquilibriumCase c = GetParam();
  const BoomSystem sys(c.all ? all_effects() : EffectSet{}, c.closed_loop ? "closed_loop" : "open_loop");
  std::vector<double> p = default_parameters();
  p[param("arm.initial_angle")] = c.angle_deg * kDeg;
  const std::vector<double> t = time_grid(0.5, 1e-3);
  const InputTable in = make_inputs(t, {0.0}, {c.angle_deg * kDeg}, c.pS);
  double x0[BoomSystem::kStates];
  sys.initial_state(0.0, p.data(), InputSource<double>(in), x0);
  // |d state/dt| / scale < 1e-9 1/s (e.g. dp/dt < 0.01 Pa/s): the Newton solve converges to rounding.
  EXPECT_LT(sys.equilibrium_residual(x0, p.data(), in, 0.0), 1e-9) << c.name;
  // Physically sensible: pressures between tank and supply, the load held.
  EXPECT_GT(x0[BoomSystem::kPA], 0.0);
  EXPECT_LT(x0[BoomSystem::kPA], c.pS);
  EXPECT_GT(x0[BoomSystem::kPB], 0.0);
  EXPECT_LT(x0[BoomSystem::kPB], c.pS);
  if (c.closed_loop) {
    EXPECT_NEAR(x0[BoomSystem::kTheta], c.angle_deg * kDeg, 0.5 * kDeg);  // small P-control steady error
    EXPECT_EQ(x0[BoomSystem::kOmega], 0.0);
  } else {
    EXPECT_EQ(x0[BoomSystem::kTheta], c.angle_deg * kDeg);
    EXPECT_LT(std::abs(x0[BoomSystem::kOmega]), 0.01);  // creep below 0.6 deg/s
  }

  const Trajectory<double> out = run(sys, p, in, t);
  ASSERT_EQ(out.samples(), t.size());
  const double omega0 = x0[BoomSystem::kOmega];
  double worst_theta = 0.0, worst_pA = 0.0, worst_pB = 0.0;
  for (std::size_t k = 0; k < out.samples(); ++k) {
    worst_theta = std::max(worst_theta, std::abs(out.output(k, output("theta")) - x0[BoomSystem::kTheta] - omega0 * t[k]));
    worst_pA = std::max(worst_pA, std::abs(out.output(k, output("pA")) - x0[BoomSystem::kPA]));
    worst_pB = std::max(worst_pB, std::abs(out.output(k, output("pB")) - x0[BoomSystem::kPB]));
  }
  // Tolerances: a start-up transient would move theta by degrees and the pressures by MPa (see
  // NaiveStartHasTransient). Open-loop creep changes the geometry slowly (|omega0| t < 1e-3 rad here),
  // which changes the holding pressures by < 1e4 Pa and theta by < 1e-5 rad beyond the linear creep.
  EXPECT_LT(worst_theta, 1e-5) << c.name;
  EXPECT_LT(worst_pA, 1e4) << c.name;
  EXPECT_LT(worst_pB, 1e4) << c.name;
}

INSTANTIATE_TEST_SUITE_P(
    Boom, BoomEquilibrium,
    ::testing::Values(EquilibriumCase{"open_all_m50", false, true, -50.0, 20e6},
                      EquilibriumCase{"open_all_m115", false, true, -115.0, 20e6},
                      EquilibriumCase{"open_none_m50", false, false, -50.0, 20e6},
                      EquilibriumCase{"open_all_m90_14MPa", false, true, -90.0, 14e6},
                      EquilibriumCase{"closed_all_m50", true, true, -50.0, 20e6},
                      EquilibriumCase{"closed_all_m115", true, true, -115.0, 20e6},
                      EquilibriumCase{"closed_none_m115", true, false, -115.0, 20e6},
                      EquilibriumCase{"closed_all_m80_14MPa", true, true, -80.0, 14e6}),
    [](const ::testing::TestParamInfo<EquilibriumCase>& info) { return std::string(info.param.name); });

TEST(Boom, NaiveStartHasTransient) {
  // The same closed-loop case started from "pressures at the bridge value, theta = theta_ref" moves:
  // this is what the consistent initial state avoids (and shows the test above can fail).
  const BoomSystem sys(all_effects(), "closed_loop");
  const std::vector<double> p = default_parameters();
  const std::vector<double> t = time_grid(0.5, 1e-3);
  const InputTable in = make_inputs(t, {0.0}, {-50.0 * kDeg});
  double x0[BoomSystem::kStates];
  sys.initial_state(0.0, p.data(), InputSource<double>(in), x0);
  double naive[BoomSystem::kStates];
  std::copy(x0, x0 + BoomSystem::kStates, naive);
  naive[BoomSystem::kTheta] = -50.0 * kDeg;
  for (int i : {BoomSystem::kPA, BoomSystem::kPB}) naive[i] = 4e6;
  EXPECT_GT(sys.equilibrium_residual(naive, p.data(), in, 0.0), 1.0);
  Rk4Options options;
  options.max_step = 1e-4;
  Trajectory<double> out;
  ASSERT_TRUE(simulate_rk4(sys, p.data(), InputSource<double>(in), t, options, &out, naive).ok);
  double worst_pB = 0.0;
  for (std::size_t k = 0; k < out.samples(); ++k) worst_pB = std::max(worst_pB, std::abs(out.output(k, output("pB")) - 4e6));
  EXPECT_GT(worst_pB, 1e6);
}

TEST(Boom, OpenLoopSignConventions) {
  // u > 0: P -> A, the cylinder extends (v > 0) and the arm turns in (theta decreases).
  const std::vector<double> p = default_parameters();
  const std::vector<double> t = time_grid(1.0, 1e-3);
  for (double u : {0.5, -0.5}) {
    const BoomSystem sys(all_effects(), "open_loop");
    std::vector<double> command(t.size());
    for (std::size_t k = 0; k < t.size(); ++k) command[k] = t[k] < 0.1 ? 0.0 : u;
    const InputTable in = make_inputs(t, command, {0.0});
    const Trajectory<double> out = run(sys, p, in, t);
    const std::size_t last = out.samples() - 1;
    const double dtheta = out.output(last, output("theta")) - out.output(0, output("theta"));
    if (u > 0) {
      EXPECT_GT(out.output(last, output("v")), 0.05);
      EXPECT_LT(dtheta, -5.0 * kDeg);
      EXPECT_GT(out.output(last, output("qA")), 0.0);
      EXPECT_LT(out.output(last, output("qB")), 0.0);
    } else {
      EXPECT_LT(out.output(last, output("v")), -0.05);
      EXPECT_GT(dtheta, 5.0 * kDeg);
      EXPECT_LT(out.output(last, output("qA")), 0.0);
    }
    // Steady spool follows the command (2nd-order lag, zeta ~ 1: settled after 1 s to 1e-6).
    EXPECT_NEAR(out.output(last, output("x")), u, 1e-3);
    // F = pA A_A - pB A_B exactly.
    const double F = out.output(last, output("pA")) * p[param("cylinder.area_A")] -
                     out.output(last, output("pB")) * p[param("cylinder.area_B")];
    EXPECT_NEAR(out.output(last, output("F")), F, 1e-6 * std::abs(F) + 1e-6);
  }
}

TEST(Boom, TransportDelayOpenLoop) {
  // A command step at t = 0.1 s reaches the spool only after D = 0.03 s (open loop: exact delay).
  const std::vector<double> p = default_parameters();
  const std::vector<double> t = time_grid(0.3, 1e-3);
  std::vector<double> command(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) command[k] = t[k] < 0.1 ? 0.0 : 0.8;
  const InputTable in = make_inputs(t, command, {0.0});
  const Trajectory<double> delayed = run(BoomSystem(all_effects(), "open_loop"), p, in, t);
  EffectSet no_delay = all_effects();
  no_delay.set(Effect::transport_delay, false);
  const Trajectory<double> prompt = run(BoomSystem(no_delay, "open_loop"), p, in, t);
  const std::size_t k_before = 128, k_after = 160;  // t = 0.128 s (< 0.13) and 0.160 s
  EXPECT_LT(std::abs(delayed.output(k_before, output("x"))), 1e-9);
  EXPECT_GT(prompt.output(k_before, output("x")), 0.05);
  EXPECT_GT(delayed.output(k_after, output("x")), 0.05);
  // Shifted by D: x_delayed(t) = x_prompt(t - D) (the command is exactly delayed; the hydraulics
  // differ slightly, but the spool does not depend on them).
  EXPECT_NEAR(delayed.output(200, output("x")), prompt.output(170, output("x")), 1e-9);
}

TEST(Boom, EffectsChangeWhatTheyShould) {
  const std::vector<double> p = default_parameters();
  const std::vector<double> t = time_grid(0.2, 1e-3);
  const InputTable rest = make_inputs(t, {0.0}, {0.0});
  double x_on[BoomSystem::kStates], x_off[BoomSystem::kStates];
  // Null leakage: the closed valve leaks, the arm creeps; tight, it holds (internal leakage off too).
  EffectSet leaky = all_effects();
  leaky.set(Effect::internal_leakage, false);
  EffectSet tight = leaky;
  tight.set(Effect::valve_null_leakage, false);
  BoomSystem(leaky, "open_loop").initial_state(0.0, p.data(), InputSource<double>(rest), x_on);
  BoomSystem(tight, "open_loop").initial_state(0.0, p.data(), InputSource<double>(rest), x_off);
  EXPECT_GT(std::abs(x_on[BoomSystem::kOmega]), 1e-5);
  EXPECT_LT(std::abs(x_off[BoomSystem::kOmega]), 1e-12);

  // During a fast motion: the drops of valve path and hose add (series orifices, pressure_losses):
  // the valve alone, at the valve-side pressure pA + q|q|/K_h^2 that the hose drop implies, passes
  // the same flow q. The supply line's drop q_P|q_P|/K_s^2 comes before it (q_P ~ qA: the P->B
  // path is at its null leakage).
  const std::vector<double> tm = time_grid(0.6, 1e-3);
  std::vector<double> command(tm.size(), 1.0);
  command[0] = 0.0;
  const InputTable move = make_inputs(tm, command, {0.0});
  const Trajectory<double> out = run(BoomSystem(all_effects(), "open_loop"), p, move, tm);
  const std::size_t k = out.samples() - 1;
  const double q = out.output(k, output("qA"));
  ASSERT_GT(q, 1e-3);  // > 60 L/min
  const double K_hose_A = p[param("hose_A.flow_coefficient")], K_hose_B = p[param("hose_B.flow_coefficient")];
  const double K_supply = p[param("supply.flow_coefficient")];
  const double qB = out.output(k, output("qB"));
  const double valve_side_A = out.state(k, BoomSystem::kPA) + q * std::abs(q) / (K_hose_A * K_hose_A);
  const double valve_side_B = out.state(k, BoomSystem::kPB) + qB * std::abs(qB) / (K_hose_B * K_hose_B);
  EXPECT_GT(valve_side_A - out.state(k, BoomSystem::kPA), 1e5);  // > 1 bar hose drop at > 60 L/min
  DirectionalValveParams<double> valve = directional_valve_defaults<double>();
  valve.nominal_flow_PA = p[param("valve.nominal_flow_PA")];
  valve.nominal_flow_PB = p[param("valve.nominal_flow_PB")];
  valve.nominal_flow_AT = p[param("valve.nominal_flow_AT")];
  valve.nominal_flow_BT = p[param("valve.nominal_flow_BT")];
  valve.null_leakage_PA = p[param("valve.null_leakage_PA")];
  valve.null_leakage_PB = p[param("valve.null_leakage_PB")];
  valve.null_leakage_AT = p[param("valve.null_leakage_AT")];
  valve.null_leakage_BT = p[param("valve.null_leakage_BT")];
  const DirectionalValveFlows<double> alone =
      directional_valve_flows(out.state(k, BoomSystem::kSpool), 20e6 - q * q / (K_supply * K_supply), 0.0, valve_side_A,
                              valve_side_B, valve);
  // Equal up to the regularisation, applied once to the series path and once to the valve alone
  // (relative 0.25 (dp_t/dp)^2 with dp_t = 0.1 bar and dp > 5 bar: < 1e-4), and the null-leakage
  // path A->T in parallel (its own copy of the hose restriction: ~1e-6).
  EXPECT_NEAR(alone.q_A, q, 1e-3 * q);
  EXPECT_GT(q * q / (K_supply * K_supply), 1e5);  // > 1 bar supply line drop
  EffectSet lossless = all_effects();
  lossless.set(Effect::pressure_losses, false).set(Effect::supply_pressure_drop, false);
  const Trajectory<double> ideal = run(BoomSystem(lossless, "open_loop"), p, move, tm);
  // Without losses the arm moves faster.
  EXPECT_GT(ideal.output(k, output("v")), out.output(k, output("v")));
}

// Report's closed-loop steps: -50 deg -> -115 deg and back, with the default P gain.
TEST(Boom, ClosedLoopStepsReachTheReference) {
  const std::vector<double> p = default_parameters();
  const std::vector<double> t = time_grid(8.0, 2e-3);
  std::vector<double> ref(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) ref[k] = (t[k] < 0.5 || t[k] >= 4.5 ? -50.0 : -115.0) * kDeg;
  const InputTable in = make_inputs(t, {0.0}, ref);
  const Trajectory<double> out = run(BoomSystem(all_effects(), "closed_loop"), p, in, t);
  auto theta_at = [&](double time) { return out.output(static_cast<std::size_t>(std::lround(time / 2e-3)), output("theta")); };
  // Within 1 deg 3.4 s after each step. The last part of the approach is slow: near the target the
  // small command |u| < 0.1 barely overcomes the friction, so the arm creeps through the regularised
  // stiction band (~0.5 deg left after 3.4 s on the way back, 0.2 deg after 7 s); the P controller's
  // own steady error to hold the load is ~0.2 deg (see the equilibrium test).
  EXPECT_NEAR(theta_at(4.4), -115.0 * kDeg, 1.0 * kDeg);
  EXPECT_NEAR(theta_at(7.9), -50.0 * kDeg, 1.0 * kDeg);
  // Large steps are fast: 65 deg in about 1.7 s at full command (piston speed ~0.4 m/s).
  EXPECT_NEAR(theta_at(2.5), -115.0 * kDeg, 2.0 * kDeg);
  EXPECT_NEAR(theta_at(6.5), -50.0 * kDeg, 2.0 * kDeg);
  // The command saturates during the large steps and never leaves [-1, 1].
  double u_max = 0.0;
  for (std::size_t k = 0; k < out.samples(); ++k) u_max = std::max(u_max, std::abs(out.output(k, output("u"))));
  EXPECT_LE(u_max, 1.0);
  EXPECT_GT(u_max, 0.99);
}

// The Jet derivative of the initial state (Newton solve + one T correction) equals the finite
// difference of the double solve: parameters arm mass, null leakage PA, controller gain, supply pS.
TEST(Boom, InitialStateDerivativesMatchFiniteDifferences) {
  for (bool closed : {false, true}) {
    const BoomSystem sys(all_effects(), closed ? "closed_loop" : "open_loop");
    const std::vector<double> base = default_parameters();
    const std::vector<double> t = time_grid(0.1, 1e-3);
    auto f = [&](const auto* in, auto* out) {
      using T = std::decay_t<decltype(in[0])>;
      std::vector<T> p(base.begin(), base.end());
      p[param("arm.arm_mass")] = in[0];
      p[param("valve.null_leakage_PA")] = in[1];
      p[param("controller.proportional_gain")] = in[2];
      const InputTable table = make_inputs(t, {0.0}, {-60.0 * kDeg});
      InputSource<T> source(table);
      T x[BoomSystem::kStates];
      sys.initial_state(T(0.0), p.data(), source, x);
      out[0] = x[BoomSystem::kPA] / T(1e6);
      out[1] = x[BoomSystem::kPB] / T(1e6);
      out[2] = closed ? x[BoomSystem::kTheta] : x[BoomSystem::kOmega];
    };
    // FD step 1e-6 of the scale (0.01 kg, 1e-9, 1e-6 /rad); the double solve converges to ~1e-13
    // (scaled residual), i.e. ~1e-4 Pa, so the FD noise is < 1e-5 relative; the T correction uses an FD
    // Jacobian (~1e-8 relative error). Tolerance 1e-4.
    hydroid::testing::expect_derivatives_match<3>(f, {1100.0, 5.86e-4, -8.0}, {1e4, 1e-3, 1.0}, 3,
                                                  closed ? "closed" : "open", 1e-4);
  }
}

// derivatives() with Jets against central differences at a state in motion (all effects on).
TEST(Boom, DerivativesMatchFiniteDifferencesInMotion) {
  const std::vector<double> base = default_parameters();
  const std::vector<double> t = time_grid(1.0, 1e-3);
  std::vector<double> command(t.size(), 0.6);
  command[0] = 0.0;
  for (bool closed : {false, true}) {
    const BoomSystem sys(all_effects(), closed ? "closed_loop" : "open_loop");
    // Closed loop: a 6 deg step keeps |Kp e| < 1 (linear controller range; deep in saturation the
    // derivative through the smooth saturation is ~1e-7 and its finite difference is rounding noise).
    std::vector<double> ref(t.size(), -56.0 * kDeg);
    ref[0] = -50.0 * kDeg;
    const InputTable in = make_inputs(t, command, ref);
    const Trajectory<double> traj = run(sys, base, in, t);
    const std::size_t k = 300;  // t = 0.3 s: spool open, arm moving
    std::vector<double> s0(traj.states.begin() + k * BoomSystem::kStates,
                           traj.states.begin() + (k + 1) * BoomSystem::kStates);
    auto f = [&](const auto* x, auto* out) {
      using T = std::decay_t<decltype(x[0])>;
      std::vector<T> s(s0.begin(), s0.end());
      std::vector<T> p(base.begin(), base.end());
      s[BoomSystem::kSpool] = x[0];
      p[param("supply.flow_coefficient")] = x[1];
      s[BoomSystem::kPA] = x[2];
      s[BoomSystem::kPB] = x[3];
      s[BoomSystem::kTheta] = x[4];
      s[BoomSystem::kOmega] = x[5];
      p[param("friction.static_force")] = x[6];
      p[param("valve.delay")] = x[7];
      InputSource<T> source(in);
      T ds[BoomSystem::kStates];
      sys.derivatives(T(0.3), s.data(), p.data(), source, ds);
      for (int i = 0; i < BoomSystem::kStates; ++i) out[i] = ds[i] / T(BoomSystem::declaration().states[i].scale);
    };
    const std::array<double, 8> x{s0[BoomSystem::kSpool], base[param("supply.flow_coefficient")], s0[BoomSystem::kPA],
                                  s0[BoomSystem::kPB],    s0[BoomSystem::kTheta], s0[BoomSystem::kOmega],
                                  base[param("friction.static_force")], base[param("valve.delay")]};
    // theta's scale 3e-2 rad (FD step 3e-8 rad). The end stop's smooth_positive(-x) = (-x + sqrt(x^2 +
    // w^2)) / 2 cancels to ~eps x, times the stop stiffness 1e9 N/m: force noise ~1e-7 N, i.e. ~1e-11
    // in domega/dt, which at a 1e-8 rad step is 1e-4 of the derivative; at 1e-7 rad the truncation is.
    const std::array<double, 8> scale{1e-2, 1e-6, 1e4, 1e4, 3e-2, 1e-2, 1e3, 1e-3};
    hydroid::testing::expect_derivatives_match<8>(f, x, scale, BoomSystem::kStates, closed ? "closed" : "open");
  }
}

}  // namespace
}  // namespace hydroid
