#pragma once
// How a reference rig is chosen: its nominal parameter values overridden by name (hydroid's
// parameter names), and the hidden effects checked against the ones it supports.

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace hydroid::reference {

/// `nominal` with `values` set by name; std::invalid_argument naming `rig` and a name it lacks.
inline std::map<std::string, double> with_values(const std::string& rig, std::map<std::string, double> nominal,
                                                 const std::map<std::string, double>& values) {
  for (const auto& [name, value] : values) {
    const auto it = nominal.find(name);
    if (it == nominal.end()) throw std::invalid_argument(rig + ": unknown parameter '" + name + "'");
    it->second = value;
  }
  return nominal;
}

/// std::invalid_argument naming `rig` for an effect of `effects` not in `supported`.
inline void check_effects(const std::string& rig, const std::set<std::string>& effects,
                          const std::vector<std::string>& supported) {
  for (const auto& e : effects)
    if (std::find(supported.begin(), supported.end(), e) == supported.end())
      throw std::invalid_argument(rig + ": unsupported effect '" + e + "'");
}

}  // namespace hydroid::reference
