#pragma once
// Configured search bounds and start values of the candidates' effect parameters in
// `hydroid diagnose`: the "diagnose" block of a whole-system fit configuration.
//
//   "diagnose": {"candidates": {
//       "slew_rate_limit": {"valve.slew_rate_limit": {"lower": 10, "upper": 2000, "start": 100}},
//       "mount_compliance": {"mount.damping": {"upper": 5e6}}}}
//
// Values in SI. Each of "lower", "upper", "start" is optional; what is not given keeps the default
// search range (diagnose.h: the table's bounds narrowed to a factor 10 around the nominal value, a
// table lower bound of 0 kept) and the default start (the diagnostics' or the table's value). A
// configured start takes precedence over the diagnostics' start. Errors (unknown effect, an effect
// the system does not support, a parameter that is not the effect's, lower >= upper, a start
// outside the bounds, a non-number) are InputErrors at the configuration key.

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "ident/core/json_document.h"
#include "models/system/declaration.h"

namespace hydroid::diagnosis {

struct ParameterSearch {
  std::optional<double> lower, upper, start;  ///< SI; unset = default
};

/// Per effect, per parameter name (the system's declared names).
using CandidateSettings = std::map<Effect, std::map<std::string, ParameterSearch>>;

/// Reads the "diagnose" block `block` (at JSON pointer `pointer` of the file `locator` knows)
/// against the system `d`. An absent/null block gives no settings.
CandidateSettings read_candidate_settings(const nlohmann::json& block, const SystemDeclaration& d,
                                          const JsonDocument& locator, const std::string& pointer = "/diagnose");

}  // namespace hydroid::diagnosis
