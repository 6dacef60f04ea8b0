// The default label's part of the mismatch matrix (tests/reference/mismatch_case.h): hydroid
// diagnose on recordings of the independently written reference simulators, fitted with the
// standard systems from the rigs' data sheets. Rows: default_label_cases() (a boom control, a boom
// and an actuator effect); the rest runs in tests/diagnosis_long/mismatch_matrix_test.cc.
// Assertions as today's matrix (case_checks.h), parameters within 15 %: the tolerance of today's
// matrix (discretisation of the fit's RK4 on sampled inputs against a finer reference, above the
// standard errors of 1-3 %), not widened for the model-form mismatch.

#include <gtest/gtest.h>

#include "tests/reference/mismatch_case.h"

namespace hydroid::diagnosis {
namespace {

class MismatchSubset : public ::testing::TestWithParam<std::string> {};

TEST_P(MismatchSubset, Diagnose) { testing::run_and_check(testing::mismatch_spec(GetParam()), 0.15); }

INSTANTIATE_TEST_SUITE_P(DefaultLabel, MismatchSubset, ::testing::ValuesIn(testing::default_label_cases()),
                         [](const auto& info) { return testing::test_name(info.param); });

}  // namespace
}  // namespace hydroid::diagnosis
