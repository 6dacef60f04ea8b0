#pragma once
// "Did you mean ...?" for a name the user misspelt: the known name with the smallest edit distance.

#include <string>
#include <vector>

namespace hydroid {

/// The entry of `candidates` nearest to `name` by Levenshtein distance, letters compared without
/// regard to case ("Coulomb_Forse" -> "coulomb_force"); the first of equally near ones. "" when
/// there are no candidates or the nearest is not reasonably close: more than max(2, L / 3) edits
/// away, L the length of the longer of the two names (a third of it wrong; a truncated
/// "valve.slew_rate" still finds "valve.slew_rate_limit"), where a suggestion would mislead.
std::string nearest_name(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace hydroid
