// The longer diagnosis matrix (label diagnosis_long): two hidden effects found through iteration,
// and further single effects of the actuator (same assertions as tests/diagnosis/diagnose_test.cc:
// true effect ranked first, half the validation gap to the noise floor closed, parameters within
// 15 %), on 3 s records at 400 Hz.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <iostream>

#include "tests/diagnosis/synthetic_case.h"

namespace hydroid::diagnosis {
namespace {

using testing::actuator_case;
using testing::draw;

constexpr double kDuration = 3.0;
constexpr double kRate = 400.0;

DiagnosisResult run_case(const testing::Case& c, int max_accepted) {
  DiagnoseOptions o;
  o.threads = 2;
  o.max_accepted = max_accepted;
  o.progress = &std::cout;
  DiagnosisResult r = diagnose(c.setup, o);
  std::cout << format_summary(r);
  std::string hidden, found;
  for (Effect e : c.hidden) hidden += (hidden.empty() ? "" : "+") + std::string(effect_name(e));
  for (Effect e : r.accepted) found += (found.empty() ? "" : "+") + std::string(effect_name(e));
  std::cout << fmt::format("| {:<28} | {:<36} | {:<36} | {:6.1f} % | {:6.1f} % | {:5.0f} s |\n", c.name, hidden,
                           found.empty() ? "(none)" : found, r.rounds.front().current.mean_fit_percent(),
                           r.final_model.mean_fit_percent(), r.wall_seconds);
  return r;
}

void expect_single(const testing::Case& c, const DiagnosisResult& r) {
  ASSERT_FALSE(r.rounds.front().candidates.empty());
  EXPECT_EQ(std::string(effect_name(r.rounds.front().candidates.front().effect)), effect_name(c.hidden.front()));
  const ModelEvaluation& base = r.rounds.front().current;
  EXPECT_GT(base.mean_nrmse() - r.final_model.mean_nrmse(), 0.5 * (base.mean_nrmse() - base.mean_noise_nrmse()));
  for (const auto& [name, truth] : c.truth) EXPECT_NEAR(r.final_model.value(name), truth, 0.15 * std::abs(truth)) << name;
}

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

}  // namespace
}  // namespace hydroid::diagnosis
