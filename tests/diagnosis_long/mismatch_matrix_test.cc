// The mismatch matrix of issue 14 (tests/reference/mismatch_case.h) without the default label's
// rows (tests/diagnosis/mismatch_subset_test.cc): every hidden effect of both rigs, two-effect
// cases and controls, recorded by the reference simulators and diagnosed with hydroid's standard
// systems. Same assertions and 15 % tolerance as the subset.

#include <gtest/gtest.h>

#include <algorithm>

#include "tests/reference/mismatch_case.h"

namespace hydroid::diagnosis {
namespace {

std::vector<std::string> long_cases() {
  std::vector<std::string> names;
  const auto& subset = testing::default_label_cases();
  for (const auto& spec : testing::mismatch_cases())
    if (std::find(subset.begin(), subset.end(), spec.name) == subset.end()) names.push_back(spec.name);
  return names;
}

class MismatchMatrix : public ::testing::TestWithParam<std::string> {};

TEST_P(MismatchMatrix, Diagnose) { testing::run_and_check(testing::mismatch_spec(GetParam()), 0.15); }

INSTANTIATE_TEST_SUITE_P(LongLabel, MismatchMatrix, ::testing::ValuesIn(long_cases()),
                         [](const auto& info) { return testing::test_name(info.param); });

}  // namespace
}  // namespace hydroid::diagnosis
