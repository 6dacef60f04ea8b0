// The longer diagnosis matrix (label diagnosis_long): two hidden effects found through iteration,
// further single effects of the actuator on 3 s records at 400 Hz, and the boom (same assertions
// as tests/diagnosis/diagnose_test.cc, tests/diagnosis/case_checks.h: true effect ranked first and
// significant, half the validation gap to the noise floor closed, parameters within 15 %).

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

// The boom (open loop, measured supply): 3 s at 250 Hz, baseline without friction or leakage.
// Measured: Coulomb friction ranked first (Stribeck a close second, reported as not separable by
// these data), Fc 6217 N within 15 %, validation fit 29.0 -> 98.3 % (noise floor reached); 470 s,
// of which the pressure_losses and supply_pressure_drop candidates take 270 and 470 s (stiff
// line and supply nodes: tiny RK4 steps), hence the long label.
TEST(DiagnoseBoomLong, CoulombFriction) {
  const auto c = testing::boom_case("boom coulomb", {Effect::coulomb_friction},
                                    {{"friction.coulomb_force", draw(111, 4000.0, 8000.0)}}, 3.0, 250.0, 111);
  testing::expect_found(c, run_case(c, 1), 0.15);
}

}  // namespace
}  // namespace hydroid::diagnosis
