// Tests of models/systems/actuator.h: one shaking-table actuator (paper Sec. 3, Fig. 9).
#include "models/systems/actuator.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "ident/simulation/step_choice.h"
#include "models/system/rk4.h"

namespace hydroid {
namespace {

constexpr double kBar = 1e5;
using A = ActuatorSystem;

std::vector<double> defaults() {
  std::vector<double> p;
  for (const auto& row : A::declaration().parameters) p.push_back(row.default_value);
  return p;
}

EffectSet all_effects() {
  EffectSet e;
  for (const auto& info : A::declaration().effects) e.set(info.effect);
  return e;
}

// Uniform time grid and input table of u(t).
struct SimRun {
  std::vector<double> time;
  InputTable table;
};
template <typename F>
SimRun make_run(double t_end, double dt, F u) {
  SimRun r;
  const int n = static_cast<int>(std::lround(t_end / dt));
  std::vector<double> values;
  for (int k = 0; k <= n; ++k) {
    r.time.push_back(k * dt);
    values.push_back(u(k * dt));
  }
  r.table = InputTable({"u"}, r.time, {values});
  EXPECT_EQ(r.table.Finalize(), "");
  return r;
}

Trajectory<double> simulate(const A& sys, const std::vector<double>& p, const SimRun& run, double step = 2e-5) {
  Trajectory<double> out;
  Rk4Options o;
  o.max_step = step;
  o.record_states = true;
  const SimulationStatus st = simulate_rk4(sys, p.data(), InputSource<double>(run.table), run.time, o, &out);
  EXPECT_TRUE(st.ok) << st.message;
  return out;
}

TEST(ActuatorSystem, DeclarationIsConsistent) {
  const auto& d = A::declaration();
  EXPECT_EQ(d.Validate(), "");
  ASSERT_EQ(d.states.size(), static_cast<std::size_t>(A::kStates));
  ASSERT_EQ(d.outputs.size(), static_cast<std::size_t>(A::kOutputs));
  ASSERT_EQ(d.parameters.size(), static_cast<std::size_t>(A::kParameters));
  // The enum used by the physics matches the declared names.
  EXPECT_EQ(d.parameter_index("valve.natural_frequency"), std::size_t(A::kWn));
  EXPECT_EQ(d.parameter_index("valve.slew_rate_limit"), std::size_t(A::kSlew));
  EXPECT_EQ(d.parameter_index("supply.return_pressure"), std::size_t(A::kPr));
  EXPECT_EQ(d.parameter_index("cylinder.cavitation_pressure"), std::size_t(A::kPvap));
  EXPECT_EQ(d.parameter_index("table.mass_share"), std::size_t(A::kMt));
  EXPECT_EQ(d.parameter_index("pump.flow"), std::size_t(A::kQp));
  EXPECT_EQ(d.parameter_index("friction.viscous_coefficient"), std::size_t(A::kBv));
  EXPECT_EQ(d.state_index("pA"), std::size_t(A::kP1));
  EXPECT_EQ(d.state_index("accumulator.va"), std::size_t(A::kVa));
  EXPECT_EQ(d.output_index("F"), std::size_t(A::kOutF));
  EXPECT_EQ(d.output_index("pS"), std::size_t(A::kOutPS));
  for (const char* e : {"transport_delay", "slew_rate_limit", "valve_overlap", "valve_null_leakage", "pressure_losses",
                        "internal_leakage", "cross_port_bleed", "coulomb_friction", "viscous_friction",
                        "mount_compliance", "supply_pressure_drop"}) {
    EXPECT_TRUE(d.supports(*effect_from_name(e))) << e;
  }
}

// At u = 0 the initial state is the static equilibrium: p1 = p2 = (Ps + Pr)/2, everything at rest,
// and every derivative vanishes (to round-off of the scaled states).
TEST(ActuatorSystem, InitialStateIsStaticEquilibriumAtNull) {
  const auto p = defaults();
  for (const EffectSet& effects : {EffectSet{}, all_effects()}) {
    const A sys(effects);
    const SimRun run = make_run(0.01, 1e-3, [](double) { return 0.0; });
    std::vector<double> x(A::kStates), dx(A::kStates);
    sys.initial_state(0.0, p.data(), InputSource<double>(run.table), x.data());
    // The pressure state sits below the physical pressure by the cavitation floor's error
    // eps_p^2 / (4 p) = 0.018 Pa.
    EXPECT_NEAR(x[A::kP1], 0.5 * (275 + 5) * kBar, 0.05);
    EXPECT_NEAR(x[A::kP2], 0.5 * (275 + 5) * kBar, 0.05);
    sys.derivatives(0.0, x.data(), p.data(), InputSource<double>(run.table), dx.data());
    for (int i = 0; i < A::kStates; ++i) {
      if (i == A::kVa) continue;
      EXPECT_NEAR(dx[i] / A::declaration().states[i].scale, 0.0, 1e-6) << A::declaration().states[i].name;
    }
    // A full accumulator creeps by sp(q_s - Qp) < eps_q^2 / (4 (Qp - q_s)) (accumulator.h): 1.75e-8
    // m^3/s for q_s = 0, 1.3 % more with the null leakage flow q_s ~ 1.9e-5 m^3/s; bound 1.05x.
    EXPECT_LE(std::abs(dx[A::kVa]), 1e-10 / (4 * p[A::kQp]) * 1.05);
  }
}

// At u = 0.3 the initial state is steady motion at the valve's flow: pressures and accelerations
// steady; the velocity is the series orifice flow over A at the load-free pressure split.
TEST(ActuatorSystem, InitialStateIsSteadyMotionForOpenValve) {
  const auto p = defaults();
  const A sys(all_effects());
  const SimRun run = make_run(0.01, 1e-3, [](double) { return 0.3; });
  std::vector<double> x(A::kStates), dx(A::kStates);
  sys.initial_state(0.0, p.data(), InputSource<double>(run.table), x.data());
  sys.derivatives(0.0, x.data(), p.data(), InputSource<double>(run.table), dx.data());
  for (int i : {A::kX, A::kLag, A::kP1, A::kP2, A::kYmDot, A::kYaDot, A::kYtDot}) {
    EXPECT_NEAR(dx[i] / A::declaration().states[i].scale, 0.0, 1e-6) << A::declaration().states[i].name;
  }
  // Hand value: xv = 0.3 - L/2 = 0.29; each path Ks = (1/(Kv xv)^2 + 1/Kb^2 + 1/Kf^2)^-1/2; with the
  // two paths in series and dp_load = friction/A ~ 0: w = Ks sqrt((Ps - Pr)/2) / A (to 1 % for the
  // leakage, bleed and friction load).
  const double Ks = 1 / std::sqrt(1 / std::pow(4e-6 * 0.29, 2) + 1 / std::pow(3.78e-6, 2) + 1 / std::pow(2.52e-6, 2));
  const double w = Ks * std::sqrt(135 * kBar) / 127e-4;  // ~0.31 m/s
  EXPECT_NEAR(x[A::kYaDot], w, 0.01 * w);
  EXPECT_GT(x[A::kP1], x[A::kP2]);  // friction load
}

// Without losses, overlap and leakage the velocity gain is the paper's linear model (A25)/(A28):
// yc_dot = Kv sqrt((Ps - Pr)/2) / A * x. Simulated: u steps to 0.1 and the valve settles.
TEST(ActuatorSystem, VelocityGainMatchesLinearisedValveFlow) {
  const auto p = defaults();
  const A sys(EffectSet{Effect::mount_compliance});
  const SimRun run = make_run(0.3, 1e-3, [](double t) { return t < 0.01 ? 0.0 : 0.1; });
  const auto out = simulate(sys, p, run);
  const double v_end = out.output(out.samples() - 1, A::kOutV);
  const double expected = 4e-6 * std::sqrt(135 * kBar) / 127e-4 * 0.1;  // 0.116 m/s
  // Residual load: the table share accelerates no more (steady), friction off; the hydraulic
  // resonance (~30 Hz, lightly damped without leakage) has decayed by the pushrod/mount damping after
  // 0.29 s to < 0.5 %.
  EXPECT_NEAR(v_end, expected, 0.005 * expected);
}

// Each effect changes the response to a 1.7 Hz sine of amplitude 0.6 (paper Sec. 6) followed by
// full-stroke command reversals (which activate the slew limit: the unconstrained spool would reach
// 2 x 0.46 wnv ~ 870 1/s > Sr), i.e. each is wired to the physics. Differences are measured against the
// all-effects run in the LVDT position, pressures, supply pressure and load-cell force, each relative
// to its scale; a switched-off effect must change them by > 1e-4.
// The combined outputs_and_derivatives (simulate_rk4 uses it at every sample and reuses the state
// derivative as the next step's first stage) equals the two separate calls exactly, at a state in
// motion with every effect on.
TEST(ActuatorSystem, CombinedEvaluationEqualsSeparateCalls) {
  const auto p = defaults();
  const A sys(all_effects());
  const SimRun run = make_run(0.3, 1e-3, [](double t) { return 0.6 * std::sin(2 * M_PI * 1.7 * t); });
  const Trajectory<double> traj = simulate(sys, p, run);
  const std::size_t k = 200;
  const double* s = &traj.states[k * A::kStates];
  const InputSource<double> in(run.table);
  std::vector<double> y(A::kOutputs), ds(A::kStates), y2(A::kOutputs), ds2(A::kStates);
  sys.outputs(0.2, s, p.data(), in, y.data());
  sys.derivatives(0.2, s, p.data(), in, ds.data());
  sys.outputs_and_derivatives(0.2, s, p.data(), in, y2.data(), ds2.data());
  EXPECT_EQ(y, y2);
  EXPECT_EQ(ds, ds2);
  EXPECT_GT(std::abs(ds[A::kP1]), 1e3);  // in motion: the pressures change
}

TEST(ActuatorSystem, EveryEffectChangesTheResponse) {
  const auto p = defaults();
  const SimRun run = make_run(0.6, 1e-3, [](double t) {
    if (t < 0.4) return 0.6 * std::sin(2 * M_PI * 1.7 * t);
    return std::fmod(t - 0.4, 0.1) < 0.05 ? 1.0 : -1.0;
  });
  const auto base = simulate(A(all_effects()), p, run);
  auto max_diff = [&](const Trajectory<double>& a, int output) {
    double d = 0;
    for (std::size_t k = 0; k < a.samples(); ++k) d = std::max(d, std::abs(a.output(k, output) - base.output(k, output)));
    return d;
  };
  double y_amp = 0;
  for (std::size_t k = 0; k < base.samples(); ++k) y_amp = std::max(y_amp, std::abs(base.output(k, A::kOutY)));
  EXPECT_GT(y_amp, 0.01);
  for (const auto& info : A::declaration().effects) {
    EffectSet e = all_effects();
    e.set(info.effect, false);
    const auto out = simulate(A(e), p, run);
    const double dy = max_diff(out, A::kOutY) / y_amp;
    const double dp = (max_diff(out, A::kOutPA) + max_diff(out, A::kOutPB)) / (100 * kBar);
    const double ds = max_diff(out, A::kOutPS) / (100 * kBar);
    const double df = max_diff(out, A::kOutF) / 1e5;
    EXPECT_GT(dy + dp + ds + df, 1e-4) << effect_name(info.effect) << " dy " << dy << " dp " << dp << " ds " << ds;
  }
}

// Supply: the accumulator discharges when the valve demand exceeds the pump share (eqs. 22-24).
TEST(ActuatorSystem, SupplyPressureDropsUnderLargeDemand) {
  const auto p = defaults();
  const SimRun run = make_run(0.6, 1e-3, [](double t) { return t < 0.01 ? 0.0 : 0.9; });
  const auto with = simulate(A(all_effects()), p, run);
  EffectSet e = all_effects();
  e.set(Effect::supply_pressure_drop, false);
  const auto without = simulate(A(e), p, run);
  const std::size_t last = with.samples() - 1;
  EXPECT_EQ(without.output(last, A::kOutPS), 275 * kBar);
  EXPECT_LT(with.output(last, A::kOutPS), 260 * kBar);
  // Gas law along the run: pa = Ps (Vs/va)^n from the recorded state.
  const double Vs = 180.0 / 275.0 * 0.1 / 7.0;
  const double va = with.state(last, A::kVa);
  EXPECT_NEAR(with.output(last, A::kOutPS), 275 * kBar * std::pow(Vs / va, 1.6), 1.0);
  EXPECT_LT(with.output(last, A::kOutV), without.output(last, A::kOutV));  // slower on a falling supply
}

// The slew limit caps the spool velocity at Sr; the end stops keep |x| <= 1.
TEST(ActuatorSystem, SpoolLimits) {
  auto p = defaults();
  p[A::kWn] = 3000.0;  // fast enough that the unconstrained spool would exceed Sr
  const SimRun run = make_run(0.05, 1e-4, [](double t) { return t < 0.01 ? -0.8 : 1.5; });
  const auto out = simulate(A(all_effects()), p, run, 5e-6);
  double max_rate = 0, max_x = 0;
  for (std::size_t k = 1; k < out.samples(); ++k) {
    max_rate = std::max(max_rate, std::abs(out.output(k, A::kOutX) - out.output(k - 1, A::kOutX)) / 1e-4);
    max_x = std::max(max_x, std::abs(out.output(k, A::kOutX)));
  }
  EXPECT_LE(max_rate, 700.0 * 1.0001);
  EXPECT_GT(max_rate, 0.99 * 700.0);
  EXPECT_LE(max_x, 1.0);
  EXPECT_GT(max_x, 0.99);
}

// Jet parameter derivatives of a whole simulated trajectory agree with central finite differences
// (bulk modulus, flow coefficient, delay, pump flow, table mass): what a fit relies on.
TEST(ActuatorSystem, TrajectoryDerivativesMatchFiniteDifferences) {
  auto p = defaults();
  // A delay that is not a multiple of the RK4 stage spacing: at D = 1 ms every 40th stage would read
  // the piecewise-linear input exactly at a sample, where d/dD is one-sided (input_source.h) and a
  // central difference averages both sides.
  p[A::kDelay] = 1.23e-3;
  const A sys(all_effects());
  const SimRun run = make_run(0.1, 1e-3, [](double t) { return 0.5 * std::sin(2 * M_PI * 10 * t) + 0.2; });
  const int which[5] = {A::kBulk, A::kKv, A::kDelay, A::kQp, A::kMt};
  using Jet = ceres::Jet<double, 5>;
  std::vector<Jet> pj(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) pj[i] = Jet(p[i]);
  for (int k = 0; k < 5; ++k) pj[which[k]].v[k] = 1.0;
  Trajectory<Jet> tj;
  Rk4Options o;
  o.max_step = 5e-5;
  ASSERT_TRUE(simulate_rk4(sys, pj.data(), InputSource<Jet>(run.table), run.time, o, &tj).ok);
  for (int k = 0; k < 5; ++k) {
    const double h = 1e-6 * std::abs(p[which[k]]);
    auto pp = p, pm = p;
    pp[which[k]] += h;
    pm[which[k]] -= h;
    Trajectory<double> a, b;
    ASSERT_TRUE(simulate_rk4(sys, pp.data(), InputSource<double>(run.table), run.time, o, &a).ok);
    ASSERT_TRUE(simulate_rk4(sys, pm.data(), InputSource<double>(run.table), run.time, o, &b).ok);
    for (int out : {A::kOutY, A::kOutPA, A::kOutF, A::kOutPS}) {
      double ref = 0, err = 0;
      for (std::size_t s = 0; s < tj.samples(); ++s) {
        const double fd = (a.output(s, out) - b.output(s, out)) / (2 * h);
        ref = std::max(ref, std::abs(tj.output(s, out).v[k]));
        err = std::max(err, std::abs(tj.output(s, out).v[k] - fd));
      }
      // Central difference with h = 1e-6 relative: the truncation error (h^2, measured: 5e-7 of the
      // largest sensitivity for table.mass_share near a pressure transient) and round-off
      // (1e-16 / 1e-6 of the output) are both below 1e-4 of the largest sensitivity.
      EXPECT_LT(err, 1e-4 * ref + 1e-12) << "parameter " << A::declaration().parameters[which[k]].name << " output "
                                          << A::declaration().outputs[out].name;
      if (which[k] != A::kQp || out == A::kOutPS) {
        EXPECT_GT(ref, 0.0);
      }
    }
  }
}

// The automatic RK4 step (fastest Jacobian eigenvalue at the initial state, what `hydroid simulate`
// uses) integrates the paper's 1.7 Hz test and full-stroke reversals stably. It is a stability bound,
// not an accuracy one (step_choice.h): measured at 3.3e-4 s against a 10x finer step, the LVDT error
// is 1.3 % of the amplitude and pA 7 bar, in the reversal transients. A step of 5e-5 s is accurate:
// measured 1.0e-4 of the amplitude in y and 0.085 bar in pA against 5e-6 s (only ~130x better, not
// the h^4 2000x: the spool end-stop gate and the cavitation floor make the reversals stiff and only
// C^1); asserted < 3e-4 and 0.3 bar.
TEST(ActuatorSystem, AutomaticStepIsStableAndFixedStepConverges) {
  const auto p = defaults();
  const A sys(all_effects());
  const SimRun run = make_run(0.6, 1e-3, [](double t) {
    if (t < 0.4) return 0.6 * std::sin(2 * M_PI * 1.7 * t);
    return std::fmod(t - 0.4, 0.1) < 0.05 ? 1.0 : -1.0;
  });
  const StepChoice choice = choose_rk4_step(sys, p.data(), run.table, 1e-3);
  ASSERT_GT(choice.step, 0.0);
  EXPECT_LT(choice.step, 1e-3);
  auto compare = [&](double h_coarse, double h_fine, double* y_err, double* p_err, double* y_amp) {
    const auto coarse = simulate(sys, p, run, h_coarse);
    const auto fine = simulate(sys, p, run, h_fine);
    ASSERT_EQ(coarse.samples(), fine.samples());
    *y_amp = *y_err = *p_err = 0;
    for (std::size_t k = 0; k < fine.samples(); ++k) {
      *y_amp = std::max(*y_amp, std::abs(fine.output(k, A::kOutY)));
      *y_err = std::max(*y_err, std::abs(coarse.output(k, A::kOutY) - fine.output(k, A::kOutY)));
      *p_err = std::max(*p_err, std::abs(coarse.output(k, A::kOutPA) - fine.output(k, A::kOutPA)));
    }
  };
  double y_err, p_err, y_amp;
  compare(choice.step, choice.step / 10, &y_err, &p_err, &y_amp);  // simulate() asserts status ok
  std::printf("automatic step %g s (fastest eigenvalue %g%+gi 1/s): y error %g of %g, pA error %g Pa\n", choice.step,
              choice.fastest_eigenvalue.real(), choice.fastest_eigenvalue.imag(), y_err, y_amp, p_err);
  EXPECT_LT(y_err, 0.03 * y_amp);
  EXPECT_LT(p_err, 15 * kBar);
  compare(5e-5, 5e-6, &y_err, &p_err, &y_amp);
  std::printf("step 5e-5 s: y error %g of %g, pA error %g Pa\n", y_err, y_amp, p_err);
  EXPECT_LT(y_err, 3e-4 * y_amp);
  EXPECT_LT(p_err, 0.3 * kBar);
}

}  // namespace
}  // namespace hydroid
