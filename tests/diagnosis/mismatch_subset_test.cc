// The default label's part of the mismatch matrix (tests/reference/mismatch_case.h): hydroid
// diagnose on recordings of the independently written reference simulators, fitted with the
// standard systems from the rigs' data sheets. Rows: default_label_cases() (a control of each rig
// and the actuator's Coulomb friction); the rest runs in tests/diagnosis_long/mismatch_matrix_test.cc.
// Assertions as today's matrix (case_checks.h), parameters within 15 %: the tolerance of today's
// matrix (discretisation of the fit's RK4 on sampled inputs against a finer reference, above the
// standard errors of 1-3 %), not widened for the model-form mismatch.
// Time: the actuator rows try every candidate but mount_compliance, whose refit alone took 5-59 s
// per row of the long matrix on 2 cores (2026-12-17; the long matrix runs the whole library).

#include <gtest/gtest.h>

#include "tests/reference/mismatch_case.h"

namespace hydroid::diagnosis {
namespace {

std::vector<Effect> candidates_of(const std::string& rig) {
  if (rig != "actuator") return {};
  std::vector<Effect> effects;
  for (const auto& info : ActuatorSystem::declaration().effects)
    if (info.effect != Effect::mount_compliance) effects.push_back(info.effect);
  return effects;
}

class MismatchSubset : public ::testing::TestWithParam<std::string> {};

TEST_P(MismatchSubset, Diagnose) {
  const auto& spec = testing::mismatch_spec(GetParam());
  testing::run_and_check(spec, 0.15, candidates_of(spec.rig));
}

INSTANTIATE_TEST_SUITE_P(DefaultLabel, MismatchSubset, ::testing::ValuesIn(testing::default_label_cases()),
                         [](const auto& info) { return testing::test_name(info.param); });

}  // namespace
}  // namespace hydroid::diagnosis
