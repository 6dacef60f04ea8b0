// The longer diagnosis matrix (label diagnosis_long): two hidden effects found through iteration,
// further single effects of the actuator on 3 s records at 400 Hz (the slew limit on a 1.5 s step
// test at 2 kHz); the boom cases are in tests/diagnosis/diagnose_boom_test.cc. Same assertions as
// tests/diagnosis/diagnose_test.cc (tests/diagnosis/case_checks.h): true effect ranked first and
// significant, half the validation gap to the noise floor closed, parameters within 15 %.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <iostream>

#include "tests/diagnosis/case_checks.h"

namespace hydroid::diagnosis {
namespace {

using testing::actuator_case;
using testing::draw;
using testing::run_case;

constexpr double kDuration = 3.0;
constexpr double kRate = 400.0;

void expect_single(const testing::Case& c, const DiagnosisResult& r) { testing::expect_found(c, r, 0.15); }

TEST(DiagnoseActuatorLong, CoulombFrictionAndInternalLeakageByIteration) {
  const auto c = actuator_case("actuator coulomb+leakage", {Effect::coulomb_friction, Effect::internal_leakage},
                               {{"friction.coulomb_force", draw(201, 1500.0, 3000.0)},
                                {"cylinder.leakage_coefficient", draw(202, 3e-11, 6e-11)}},
                               kDuration, kRate, 201);
  const DiagnosisResult r = run_case(c, 3);
  ASSERT_EQ(r.accepted.size(), 2u) << r.verdict;
  std::vector<std::string> found{effect_name(r.accepted[0]), effect_name(r.accepted[1])};
  std::sort(found.begin(), found.end());
  EXPECT_EQ(found, (std::vector<std::string>{"coulomb_friction", "internal_leakage"}));
  for (const auto& [name, truth] : c.truth) EXPECT_NEAR(r.final_model.value(name), truth, 0.15 * std::abs(truth)) << name;
}

TEST(DiagnoseActuatorLong, ValveNullLeakage) {
  const auto c = actuator_case("actuator null leakage", {Effect::valve_null_leakage},
                               {{"valve.null_opening", draw(203, 4e-3, 8e-3)}}, kDuration, kRate, 203);
  expect_single(c, run_case(c, 1));
}

TEST(DiagnoseActuatorLong, CrossPortBleed) {
  const auto c = actuator_case("actuator bleed", {Effect::cross_port_bleed},
                               {{"cylinder.bleed_coefficient", draw(204, 1.5e-7, 3e-7)}}, kDuration, kRate, 204);
  expect_single(c, run_case(c, 1));
}

TEST(DiagnoseActuatorLong, ValveOverlap) {
  const auto c = actuator_case("actuator overlap", {Effect::valve_overlap}, {{"valve.overlap", draw(205, 0.02, 0.04)}},
                               kDuration, kRate, 205);
  expect_single(c, run_case(c, 1));
}

TEST(DiagnoseActuatorLong, SecondControl) {
  const auto c = actuator_case("actuator control 2", {}, {}, kDuration, kRate, 206);
  const DiagnosisResult r = run_case(c, 1);
  EXPECT_EQ(r.verdict, "no significant discrepancy");
}

/// Recovered against true value, one line per quantity, for the case table.
void print_recovered(const std::string& quantity, double recovered, double truth) {
  std::cout << fmt::format("  {}: recovered {:.4g}, true {:.4g} ({:+.1f} %)\n", quantity, recovered, truth,
                           100.0 * (recovered / truth - 1.0));
}

// A sluggish spool: slew limit 100-200 1/s (the paper's valve: 700 1/s). The multisine moves the
// spool at ~1 1/s and no command this load can follow moves it faster than ~25 1/s (force limit
// A Ps / Mt ~ 30 m/s^2), so the case adds doublets of command steps of several sizes with 4 ms
// edges (a step test: edges of 0.1-0.6 move the spool at 40-240 1/s, so the small ones stay under
// the limit and a transport delay cannot mimic it), sampled at 2 kHz so an edge spans 8 samples.
// Doublets of 0.3-1.0 were tried first: found as well, but the extended model stopped at 73 sigma^2
// (validation) against 12 with these, the pressure transients being too sharp for the fit's RK4.
TEST(DiagnoseActuatorLong, SlewRateLimit) {
  const double duration = 1.5, rate = 2000.0;
  const auto estimation = testing::with_doublets(testing::estimation_input(0.025), {0.1, 0.3, -0.2, 0.25}, 0.1, 0.25,
                                                 0.01, 0.004);
  const auto validation = testing::with_doublets(testing::validation_input(0.03, duration), {0.25, -0.15, 0.3, -0.2},
                                                 0.05, 0.3, 0.012, 0.004);
  const auto c = actuator_case("actuator slew limit", {Effect::slew_rate_limit},
                               {{"valve.slew_rate_limit", draw(207, 100.0, 200.0)}}, duration, rate, 207, estimation,
                               validation);
  const DiagnosisResult r = run_case(c, 1);
  print_recovered("valve.slew_rate_limit", r.final_model.value("valve.slew_rate_limit"),
                  c.truth.at("valve.slew_rate_limit"));
  expect_single(c, r);
}

// A restricted manifold: Kf 0.6-1.2e-6 (the paper's 2.52e-6, i.e. 400 l/min at 70 bar) with the
// valve body at its default Kb. The losses enter only through the series coefficient
// Kl = Kb Kf / sqrt(Kb^2 + Kf^2) (eqs. 14-15, models/valve/servovalve.h): Kb and Kf are not
// separately identifiable, so Kl is asserted.
TEST(DiagnoseActuatorLong, PressureLosses) {
  const auto c = actuator_case("actuator pressure losses", {Effect::pressure_losses},
                               {{"manifold.flow_coefficient", draw(208, 0.6e-6, 1.2e-6)}}, kDuration, kRate, 208);
  const DiagnosisResult r = run_case(c, 1);
  const double kb_true = ActuatorSystem::declaration().parameters[ActuatorSystem::kKb].default_value;
  const double kl_true = series_coefficient(kb_true, c.truth.at("manifold.flow_coefficient"));
  const double kl = series_coefficient(r.final_model.value("valve.body_coefficient"),
                                       r.final_model.value("manifold.flow_coefficient"));
  print_recovered("series loss coefficient Kl", kl, kl_true);
  testing::expect_found_effect(c, r);
  EXPECT_NEAR(kl, kl_true, 0.15 * kl_true);
}

// A loose cylinder mount: Km 2-4e8 N/m (default 1.5e9) with the pushrod at its default Kp, on the
// standard commands doubled (y moves ~38 mm): the body and pushrod resonances (~100 and ~580 Hz)
// are far above the tones (<= 7.3 Hz), where the mount and pushrod act as one series spring
// 1 / (1/Km + 1/Kp) between LVDT and table (eqs. 25-28). Km, Kp, Mc and the dampings are not
// separately identifiable from y, pA, pB; the series stiffness is asserted.
TEST(DiagnoseActuatorLong, MountCompliance) {
  const auto c = actuator_case("actuator mount compliance", {Effect::mount_compliance},
                               {{"mount.stiffness", draw(209, 2e8, 4e8)}}, kDuration, kRate, 209, 2.0);
  const DiagnosisResult r = run_case(c, 1);
  auto series = [](double km, double kp) { return 1.0 / (1.0 / km + 1.0 / kp); };
  const double kp_true = ActuatorSystem::declaration().parameters[ActuatorSystem::kKp].default_value;
  const double ks_true = series(c.truth.at("mount.stiffness"), kp_true);
  const double ks = series(r.final_model.value("mount.stiffness"), r.final_model.value("pushrod.stiffness"));
  print_recovered("series stiffness Km Kp / (Km + Kp)", ks, ks_true);
  testing::expect_found_effect(c, r);
  EXPECT_NEAR(ks, ks_true, 0.15 * ks_true);
}

// A worn pump: Qp 0.5-0.8 l/s (35-55 % of this actuator's 1.43 l/s share), on the standard commands
// doubled (peak demand ~1.75 l/s, so the accumulator discharges; supply sags by ~5-25 bar). To
// first order pa = Ps (1 - n (va - Vs) / Vs) with Vs = P0 V0 / Ps (eqs. 20-21): the data fix Qp
// and the gas stiffness n Ps / Vs, not V0, P0 and n apart; those two are asserted.
TEST(DiagnoseActuatorLong, SupplyPressureDrop) {
  const auto c = actuator_case("actuator supply drop", {Effect::supply_pressure_drop},
                               {{"pump.flow", draw(210, 0.5e-3, 0.8e-3)}}, kDuration, kRate, 210, 2.0);
  const DiagnosisResult r = run_case(c, 1);
  const auto& rows = ActuatorSystem::declaration().parameters;
  auto gas_stiffness = [&](double v0, double p0, double n) {
    const double ps = rows[ActuatorSystem::kPs].default_value;
    return n * ps / (p0 * v0 / ps);
  };
  const double stiffness_true = gas_stiffness(rows[ActuatorSystem::kV0].default_value,
                                              rows[ActuatorSystem::kP0].default_value,
                                              rows[ActuatorSystem::kN].default_value);
  const double stiffness = gas_stiffness(r.final_model.value("accumulator.volume"),
                                         r.final_model.value("accumulator.precharge_pressure"),
                                         r.final_model.value("accumulator.polytropic_index"));
  print_recovered("pump.flow", r.final_model.value("pump.flow"), c.truth.at("pump.flow"));
  print_recovered("gas stiffness n Ps / Vs [Pa/m^3]", stiffness, stiffness_true);
  testing::expect_found_effect(c, r);
  EXPECT_NEAR(r.final_model.value("pump.flow"), c.truth.at("pump.flow"), 0.15 * c.truth.at("pump.flow"));
  EXPECT_NEAR(stiffness, stiffness_true, 0.15 * stiffness_true);
}

}  // namespace
}  // namespace hydroid::diagnosis

