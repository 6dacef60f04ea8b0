// The near-null space of a Jacobian names the parameter combinations data cannot separate
// (ident/quality/null_space.h).

#include "ident/quality/null_space.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace hydroid::quality {
namespace {

using ::testing::MatchesRegex;

TEST(NullSpace, EqualColumnsGiveTheirDifference) {
  // r = (p1 + p2) t: only the sum is seen, so the direction (1, -1)/sqrt(2) is free; c is separate.
  Eigen::MatrixXd j(4, 3);
  for (int k = 0; k < 4; ++k) {
    const double t = 1.0 + k;
    j(k, 0) = t;
    j(k, 1) = t;
    j(k, 2) = t * t;
  }
  const auto directions = unidentifiable_directions(j, {"p1", "p2", "c"});
  ASSERT_EQ(directions.size(), 1u);
  EXPECT_LT(directions[0].singular_value_ratio, 1e-12);
  EXPECT_THAT(directions[0].direction, MatchesRegex(R"( \+0\.71\*p1 -0\.71\*p2| -0\.71\*p1 \+0\.71\*p2)"));
  EXPECT_THAT(describe(directions[0]),
              MatchesRegex(R"(rank-deficient Jacobian \(singular value ratio .*\): the data cannot separate the )"
                           R"(direction .*p1 .*p2 \(column-normalised units\))"));
}

TEST(NullSpace, ScalesDoNotDecideAndFullRankGivesNone) {
  // Columns 1e-6 and 1e6 in size but independent: nothing unidentifiable once normalised.
  Eigen::MatrixXd j(3, 2);
  j << 1e-6, 1e6, 2e-6, -1e6, 3e-6, 5e5;
  EXPECT_TRUE(unidentifiable_directions(j, {"a", "b"}).empty());
  // A zero column is a direction of its own.
  Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(3, 2);
  zero.col(0) << 1.0, 2.0, 3.0;
  const auto directions = unidentifiable_directions(zero, {"a", "b"});
  ASSERT_EQ(directions.size(), 1u);
  EXPECT_THAT(directions[0].direction, MatchesRegex(R"( [+-]1\.00\*b)"));
}

TEST(NullSpace, MoreParametersThanResidualsLeavesTheRestFree) {
  Eigen::MatrixXd j(1, 2);
  j << 1.0, 1.0;
  EXPECT_EQ(unidentifiable_directions(j, {"a", "b"}).size(), 1u);
}

}  // namespace
}  // namespace hydroid::quality
