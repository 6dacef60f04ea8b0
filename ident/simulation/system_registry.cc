#include "ident/simulation/system_registry.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace hydroid {

// Anchors of the systems registered from ident/systems/*.cc with HYDROID_REGISTER_SYSTEM. The
// library is static: a .cc whose symbols nobody references is not linked, and its registration
// would silently not happen. Referencing its anchor here (find_system and registered_systems call
// builtin_anchors) keeps it in every executable that uses the registry. One line per system:
// `extern const bool NAME;` in namespace hydroid::system_anchors and `&system_anchors::NAME` in
// the list below.

namespace system_anchors {
extern const bool actuator;     // ident/systems/actuator.cc
extern const bool boom;         // ident/systems/boom.cc
extern const bool table;        // ident/systems/table.cc
extern const bool valve_bench;  // ident/systems/valve_bench.cc
}  // namespace system_anchors

namespace {

std::map<std::string, SystemEntry>& registry() {
  static std::map<std::string, SystemEntry> entries;
  return entries;
}

std::size_t builtin_anchors() {
  static const std::vector<const bool*> anchors = {&system_anchors::actuator, &system_anchors::boom,
                                                    &system_anchors::table, &system_anchors::valve_bench};
  return anchors.size();
}

}  // namespace

const char* integrator_name(Integrator integrator) {
  return integrator == Integrator::rk4 ? "rk4" : "rosenbrock";
}

Integrator integrator_from_name(const std::string& name, const SourceLocation& where) {
  if (name == "rk4") return Integrator::rk4;
  if (name == "rosenbrock") return Integrator::rosenbrock;
  throw InputError(where, "unknown integrator '" + name + "'; expected rk4 (fixed step) or rosenbrock (adaptive stiff reference)");
}

std::string SimulationOptions::Validate() const {
  if (!(step >= 0.0) || !std::isfinite(step)) return "simulation step must be a finite number >= 0 (0 = automatic)";
  if (!(divergence_factor > 1.0)) return "divergence factor must be > 1";
  if (std::string m = step_choice.Validate(); !m.empty()) return m;
  if (std::string m = rosenbrock.Validate(); !m.empty()) return m;
  return "";
}

bool register_system(SystemEntry entry) {
  auto& entries = registry();
  if (entries.count(entry.name) > 0) throw std::logic_error("system '" + entry.name + "' registered twice");
  const std::string name = entry.name;
  entries.emplace(name, std::move(entry));
  return true;
}

std::vector<const SystemEntry*> registered_systems() {
  builtin_anchors();
  std::vector<const SystemEntry*> out;
  for (const auto& [name, entry] : registry()) out.push_back(&entry);
  return out;
}

const SystemEntry* find_system(const std::string& name) {
  builtin_anchors();
  const auto it = registry().find(name);
  return it == registry().end() ? nullptr : &it->second;
}

std::string registered_system_names() {
  std::string out;
  for (const SystemEntry* entry : registered_systems()) {
    if (!out.empty()) out += ", ";
    out += entry->name;
  }
  return out.empty() ? "(none)" : out;
}

const SystemEntry& require_system(const std::string& name, const SourceLocation& where) {
  const SystemEntry* entry = find_system(name);
  if (entry == nullptr) {
    throw InputError(where, "unknown system '" + name + "'; registered systems: " + registered_system_names());
  }
  return *entry;
}

}  // namespace hydroid
