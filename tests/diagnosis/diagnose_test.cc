// hydroid diagnose on synthetic experiments with ONE hidden effect (magnitude drawn from a seeded
// RNG), a validation experiment with a different input, and a baseline without the effect. Every
// case runs the whole candidate library of the system on both cores. Asserted (case_checks.h):
//   - the hidden effect is ranked first and is significant;
//   - the extended model closes at least half the gap between the baseline validation NRMSE and the
//     noise floor (sigma / range, mean over the signals);
//   - the hidden effect's parameters are recovered within 15 % (the fit integrates RK4 on the
//     sampled input while the data come from the Rosenbrock reference on a 4x finer input: the
//     model-structure error, not the noise (SE ~ 1-3 %), dominates the tolerance);
//   - control cases (nothing hidden) end "no significant discrepancy".
// Prints a table: case, hidden effect, effect found, validation fit % before/after, dBIC.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <iostream>

#include "tests/diagnosis/case_checks.h"

namespace hydroid::diagnosis {
namespace {

using testing::actuator_case;
using testing::draw;
using testing::expect_found;
using testing::run_case;

constexpr double kDuration = 2.0;  // [s]
constexpr double kRate = 400.0;    // [Hz]

TEST(DiagnoseActuator, CoulombFriction) {
  const auto c = actuator_case("actuator coulomb", {Effect::coulomb_friction},
                               {{"friction.coulomb_force", draw(101, 1500.0, 3000.0)}}, kDuration, kRate, 101);
  const DiagnosisResult r = run_case(c, 1);
  expect_found(c, r, 0.15);
}

TEST(DiagnoseActuator, TransportDelay) {
  const auto c = actuator_case("actuator delay", {Effect::transport_delay}, {{"valve.delay", draw(102, 4e-3, 8e-3)}},
                               kDuration, kRate, 102);
  const DiagnosisResult r = run_case(c, 1);
  expect_found(c, r, 0.15);
  // The mount's refit ends with its dampings on a bound, not a stiffness or the body mass: that is
  // not the wrong resonance basin, so no segmented second fit (docs/diagnose.md).
  bool mount_tried = false;
  for (const CandidateResult& cand : r.rounds.front().candidates)
    if (cand.effect == Effect::mount_compliance) {
      mount_tried = true;
      EXPECT_EQ(cand.fit_stage.find("segmented"), std::string::npos) << cand.fit_stage;
    }
  EXPECT_TRUE(mount_tried);
}

TEST(DiagnoseActuator, InternalLeakage) {
  const auto c = actuator_case("actuator internal leakage", {Effect::internal_leakage},
                               {{"cylinder.leakage_coefficient", draw(103, 3e-11, 6e-11)}}, kDuration, kRate, 103);
  const DiagnosisResult r = run_case(c, 1);
  expect_found(c, r, 0.15);
}

// Viscous friction is the weakest effect of the set (baseline validation fit 92 %). It was once a
// known failure: the validation input jumped into its hold, and a jump is placed differently by the
// reference's fine input grid and by the fit's interpolation of the samples, which left a misfit of
// ~15 sigma^2 that no effect could remove. With the hold faded in and out (synthetic_case.h) the
// control baseline sits at the noise (0.95 sigma^2) and this case closes the whole gap.
TEST(DiagnoseActuator, ViscousFriction) {
  const auto c = actuator_case("actuator viscous", {Effect::viscous_friction},
                               {{"friction.viscous_coefficient", draw(104, 1.2e4, 1.8e4)}}, kDuration, kRate, 104);
  const DiagnosisResult r = run_case(c, 1);
  expect_found(c, r, 0.15);
}

TEST(DiagnoseActuator, ControlWithoutHiddenEffect) {
  const auto c = actuator_case("actuator control", {}, {}, kDuration, kRate, 105);
  const DiagnosisResult r = run_case(c, 1);
  EXPECT_EQ(r.verdict, "no significant discrepancy");
  EXPECT_TRUE(r.accepted.empty());
}

// Issue 14 items 2 and 6: the delay's search range configured to end at 2 ms, below the hidden
// 4-8 ms. The delay still gains most (a delay of 2 ms is better than none), but ends on its bound:
// it compensates, is not accepted, and the large misfit left is an "unexplained discrepancy".
TEST(DiagnoseActuator, CandidateOnItsConfiguredBoundIsCompensating) {
  const auto c = actuator_case("actuator delay, narrow range", {Effect::transport_delay},
                               {{"valve.delay", draw(102, 4e-3, 8e-3)}}, kDuration, kRate, 102);
  CandidateSettings settings;
  settings[Effect::transport_delay]["valve.delay"].upper = 2e-3;
  const DiagnosisResult r = testing::run_candidates(c, {Effect::transport_delay}, settings);
  const DiagnoseOptions o;  // the default noise floor
  ASSERT_EQ(r.rounds.front().candidates.size(), 1u);
  const CandidateResult& cand = r.rounds.front().candidates.front();
  EXPECT_TRUE(cand.compensating) << cand.reason;
  EXPECT_FALSE(cand.significant);
  EXPECT_NEAR(cand.parameters.front().value, 2e-3, 1e-5);
  EXPECT_TRUE(r.accepted.empty());
  EXPECT_EQ(r.verdict, "unexplained discrepancy");
  EXPECT_EQ(r.verdict_kind, Verdict::unexplained_discrepancy);
  EXPECT_GT(r.final_model.validation_mean_square, o.noise_floor_factor);
  const std::string summary = format_summary(r);
  EXPECT_NE(summary.find("compensating (not accepted): transport_delay: compensating: valve.delay = 0.002 s ended on "
                         "its search bound"),
            std::string::npos);
  EXPECT_NE(summary.find("best candidate 1: transport_delay falls short: compensating"), std::string::npos);
  EXPECT_NE(summary.find("residual: "), std::string::npos);
  EXPECT_EQ(to_json(r)["verdict_kind"], "unexplained_discrepancy");
}

// Issue 14 item 2: hidden Coulomb friction with only the leakage candidates tried. Nothing is
// accepted, but the validation residual is far above the noise floor: "unexplained discrepancy",
// not "no significant discrepancy", with the strongest finding of the diagnostics.
TEST(DiagnoseActuator, LargeMisfitWithoutACandidateIsUnexplained) {
  const auto c = actuator_case("actuator coulomb, no friction candidate", {Effect::coulomb_friction},
                               {{"friction.coulomb_force", draw(101, 1500.0, 3000.0)}}, kDuration, kRate, 101);
  const DiagnosisResult r = testing::run_candidates(c, {Effect::internal_leakage, Effect::cross_port_bleed});
  const std::string summary = format_summary(r);
  EXPECT_EQ(r.verdict, "unexplained discrepancy");
  EXPECT_GT(r.final_model.validation_mean_square, 5.0);  // baseline fit ~80 %: tens of sigma^2
  ASSERT_FALSE(r.rounds.back().findings.empty());
  EXPECT_NE(summary.find("residual: " + r.rounds.back().findings.front().text), std::string::npos);
  EXPECT_NE(summary.find("best candidate 1: "), std::string::npos);
}

}  // namespace
}  // namespace hydroid::diagnosis
