// Suggestions for misspelt names (ident/core/nearest_name.h): the one rule every reader uses.

#include "ident/core/nearest_name.h"

#include <gtest/gtest.h>

namespace hydroid {
namespace {

TEST(NearestName, PicksTheSmallestEditDistance) {
  EXPECT_EQ(nearest_name("coulomb_forse", {"static_force", "coulomb_force", "viscous_coefficient"}), "coulomb_force");
  EXPECT_EQ(nearest_name("valve.natural_frequncy", {"valve.damping_ratio", "valve.natural_frequency"}),
            "valve.natural_frequency");
  EXPECT_EQ(nearest_name("closed_lop", {"open_loop", "closed_loop"}), "closed_loop");
}

TEST(NearestName, IgnoresCase) {
  EXPECT_EQ(nearest_name("Coulomb_Force", {"static_force", "coulomb_force"}), "coulomb_force");
  EXPECT_EQ(nearest_name("PS", {"pT", "pS"}), "pS");
  EXPECT_EQ(nearest_name("ab", {"ax", "xb"}), "ax");  // equally near: the first
}

TEST(NearestName, SuggestsNothingWhenNoneIsClose) {
  // Up to max(2, L / 3) edits, L the longer name's length: "pSup" -> "pS" (2 edits) and a truncated
  // name (6 edits of 21) are suggestions, a different word (11 edits of 11) is not.
  EXPECT_EQ(nearest_name("pSup", {"pS", "pT", "u"}), "pS");
  EXPECT_EQ(nearest_name("valve.slew_rate", {"valve.delay", "valve.slew_rate_limit"}), "valve.slew_rate_limit");
  EXPECT_EQ(nearest_name("friction", {"valve_delay", "supply_pressure"}), "");
  // 12 letters allow 4 edits: 4 is suggested, 5 is not.
  EXPECT_EQ(nearest_name("abcdefghijkl", {"abcdefghwxyz"}), "abcdefghwxyz");
  EXPECT_EQ(nearest_name("abcdefghijkl", {"abcdefgvwxyz"}), "");
}

TEST(NearestName, NoCandidatesNoSuggestion) {
  EXPECT_EQ(nearest_name("x", {}), "");
  EXPECT_EQ(nearest_name("", {"a", "bcd"}), "a");
}

}  // namespace
}  // namespace hydroid
