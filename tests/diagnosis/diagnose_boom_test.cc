// Hidden-effect cases of the boom: every effect the boom supports, one per case, plus a control
// (~1 s each on 2 threads: with the lines lumped, models/systems/boom.h, RK4 runs at the sample
// period). Open loop with measured pS = 200 bar, 3 s at 250 Hz (synthetic_case.h:
// boom_case; baseline without effects, nominal flows P->A and P->B free). Assertions of
// tests/diagnosis/case_checks.h: the true effect ranked first and significant, at least half the
// validation gap to the noise floor closed, the effect's parameters within 15 % (as for the
// actuator: RK4 on the sampled input against the Rosenbrock reference on a 4x finer grid dominates
// the standard errors of 1-3 %).
// Flow effects (line and supply losses) need flow: their cases use 3x the standard command (valve
// openings up to ~16 %, ~30 l/min); at 1x (~7 l/min) a 2-bar-at-100-l/min hose drops ~0.05 bar,
// the pressure noise.

#include <gtest/gtest.h>

#include "tests/diagnosis/case_checks.h"

namespace hydroid::diagnosis {
namespace {

using testing::boom_case;
using testing::draw;
using testing::expect_found;
using testing::run_case;

constexpr double kDuration = 3.0;  // [s]
constexpr double kRate = 250.0;    // [Hz]

TEST(DiagnoseBoom, CoulombFriction) {
  const auto c = boom_case("boom coulomb", {Effect::coulomb_friction},
                           {{"friction.coulomb_force", draw(111, 4000.0, 8000.0)}}, kDuration, kRate, 111);
  expect_found(c, run_case(c, 1), 0.15);
}

TEST(DiagnoseBoom, TransportDelay) {
  const auto c = boom_case("boom delay", {Effect::transport_delay}, {{"valve.delay", draw(112, 0.015, 0.04)}},
                           kDuration, kRate, 112);
  expect_found(c, run_case(c, 1), 0.15);
}

TEST(DiagnoseBoom, ValveNullLeakage) {
  const double scale = draw(113, 0.8, 1.6);  // of the report's leakage openings
  const auto c = boom_case("boom null leakage", {Effect::valve_null_leakage},
                           {{"valve.null_leakage_PA", 5.86e-4 * scale},
                            {"valve.null_leakage_PB", 5.86e-4 * scale},
                            {"valve.null_leakage_AT", 1.15e-3 * scale},
                            {"valve.null_leakage_BT", 1.15e-3 * scale}},
                           kDuration, kRate, 113);
  expect_found(c, run_case(c, 1), 0.15);
}

TEST(DiagnoseBoom, StribeckFriction) {
  const auto c = boom_case("boom stribeck", {Effect::stribeck_friction},
                           {{"friction.static_force", draw(114, 6000.0, 10000.0)},
                            {"friction.stribeck_velocity", draw(115, 0.006, 0.015)}},
                           kDuration, kRate, 114);
  expect_found(c, run_case(c, 1), 0.15);
}

TEST(DiagnoseBoom, ViscousFriction) {
  const auto c = boom_case("boom viscous", {Effect::viscous_friction},
                           {{"friction.viscous_coefficient", draw(116, 2e4, 4e4)}}, kDuration, kRate, 116);
  expect_found(c, run_case(c, 1), 0.15);
}

// Without friction the oil column rings at ~9.4 Hz through the whole record, so the simulation
// error of a hose modulus has a minimum per cycle alignment: from the nominal start (2.2x the truth)
// single shooting stopped with hose_B at its bound. The candidate is also fitted by multiple
// shooting on one-period segments of the resonance the residual spectrum shows (diagnose.cc).
TEST(DiagnoseBoom, HoseCompliance) {
  const double modulus = draw(117, 3e8, 5e8);
  const auto c = boom_case("boom hose compliance", {Effect::hose_compliance},
                           {{"hose_A.bulk_modulus", modulus}, {"hose_B.bulk_modulus", modulus}}, kDuration, kRate, 117);
  expect_found(c, run_case(c, 1), 0.15);
}

TEST(DiagnoseBoom, PressureLosses) {
  const double K = draw(118, 1.2e-6, 2e-6);  // 7-19 bar at 100 l/min
  const auto c = boom_case("boom pressure losses", {Effect::pressure_losses},
                           {{"hose_A.flow_coefficient", K}, {"hose_B.flow_coefficient", K}}, kDuration, kRate, 118, 5.0);
  expect_found(c, run_case(c, 1), 0.15);
}

TEST(DiagnoseBoom, InternalLeakage) {
  const auto c = boom_case("boom internal leakage", {Effect::internal_leakage},
                           {{"cylinder.internal_leakage", draw(119, 4e-13, 8e-13)}}, kDuration, kRate, 119);
  expect_found(c, run_case(c, 1), 0.15);
}

TEST(DiagnoseBoom, SupplyPressureDrop) {
  const auto c = boom_case("boom supply drop", {Effect::supply_pressure_drop},
                           {{"supply.flow_coefficient", draw(120, 0.8e-6, 1.2e-6)}}, kDuration, kRate, 120, 5.0);
  expect_found(c, run_case(c, 1), 0.15);
}

TEST(DiagnoseBoom, ControlWithoutHiddenEffect) {
  const auto c = boom_case("boom control", {}, {}, kDuration, kRate, 121);
  const DiagnosisResult r = run_case(c, 1);
  EXPECT_EQ(r.verdict, "no significant discrepancy");
  EXPECT_TRUE(r.accepted.empty());
}

// Issue 14 item 3: a candidate whose refit ends far worse than the model it extends has not
// converged; it is restarted (the diagnostics' start, then a short multistart over its search
// range) before it is ranked. In the internal-leakage case the hose_compliance refit from the
// table's modulus (7e8 Pa, started at the baseline's estimate) rings out of phase with the data
// and stops at dBIC ~ +3.6e6; the restarts find a fit no worse than the baseline (dBIC <= 0). The
// full library still names internal_leakage here (InternalLeakage above).
TEST(DiagnoseBoom, FailedRefitIsRestarted) {
  const auto c = boom_case("boom internal leakage, hose candidate only", {Effect::internal_leakage},
                           {{"cylinder.internal_leakage", draw(119, 4e-13, 8e-13)}}, kDuration, kRate, 119);
  CandidateSettings settings;
  for (const char* hose : {"hose_A.bulk_modulus", "hose_B.bulk_modulus"}) settings[Effect::hose_compliance][hose].start = 7e8;
  const DiagnosisResult r = testing::run_candidates(c, {Effect::hose_compliance}, settings);
  const DiagnoseOptions o;  // the default restart rule
  ASSERT_EQ(r.rounds.front().candidates.size(), 1u);
  const CandidateResult& cand = r.rounds.front().candidates.front();
  ASSERT_FALSE(cand.restarts.empty()) << "first refit dBIC " << cand.first_delta_bic;
  EXPECT_GT(cand.first_delta_bic, o.restart_share * r.rounds.front().current.chi2);  // far worse: restarted
  EXPECT_LE(cand.delta_bic, 0.0);
  EXPECT_NE(format_summary(r).find("restarted hose_compliance"), std::string::npos);
  EXPECT_EQ(to_json(r)["rounds"][0]["candidates"][0]["restarts"].size(), cand.restarts.size());
}

}  // namespace
}  // namespace hydroid::diagnosis
