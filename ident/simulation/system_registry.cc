#include "ident/simulation/system_registry.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace hydroid {

namespace {

std::map<std::string, SystemEntry>& registry() {
  static std::map<std::string, SystemEntry> entries;
  return entries;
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
  builtin_system_anchors();
  std::vector<const SystemEntry*> out;
  for (const auto& [name, entry] : registry()) out.push_back(&entry);
  return out;
}

const SystemEntry* find_system(const std::string& name) {
  builtin_system_anchors();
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
