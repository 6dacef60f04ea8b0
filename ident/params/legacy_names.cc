#include "ident/params/legacy_names.h"

#include <algorithm>
#include <map>
#include <regex>

#include "ident/core/nearest_name.h"

namespace hydroid {
namespace {

// Old name -> current name. Every old name is unique across the fits that wrote it (the valve,
// friction, chamber-pressure and frequency tables), so the model is not needed except for
// opening tables.
const std::map<std::string, std::string>& renames() {
  static const std::map<std::string, std::string> table = [] {
    std::map<std::string, std::string> t = {
        // valve dynamics and the frequency valve stage
        {"valve_natural_frequency", "valve.natural_frequency"},
        {"valve_damping_ratio", "valve.damping_ratio"},
        {"valve_delay", "valve.delay"},
        {"valve_slew_rate_limit", "valve.slew_rate_limit"},
        {"valve_pole", "valve.pole"},
        {"valve_pole_1", "valve.pole_1"},
        {"valve_pole_2", "valve.pole_2"},
        {"valve_dc_gain", "valve.dc_gain"},
        // friction force balance
        {"moving_mass", "load.moving_mass"},
        {"force_offset", "load.force_offset"},
        // chamber pressure (differential and symmetric cylinder)
        {"area_A", "cylinder.area_A"},
        {"area_B", "cylinder.area_B"},
        {"stroke", "cylinder.stroke"},
        {"dead_volume_A", "cylinder.dead_volume_A"},
        {"dead_volume_B", "cylinder.dead_volume_B"},
        {"internal_leakage", "cylinder.internal_leakage"},
        {"end_stop_stiffness", "cylinder.end_stop_stiffness"},
        {"end_stop_damping", "cylinder.end_stop_damping"},
        {"leakage_coefficient", "cylinder.leakage_coefficient"},
        {"bleed_coefficient", "cylinder.bleed_coefficient"},
        {"minimum_volume", "cylinder.minimum_volume"},
        {"cavitation_pressure", "cylinder.cavitation_pressure"},
        {"initial_pA", "cylinder.initial_pA"},
        {"initial_pB", "cylinder.initial_pB"},
        // chamber pressure and the frequency hydraulic stage
        {"bulk_modulus", "cylinder.bulk_modulus"},
        {"piston_area", "cylinder.piston_area"},
        {"half_volume", "cylinder.half_volume"},
        // frequency mechanical and hydraulic stages (models/linear/actuator_appendix.h)
        {"table_mass", "table.mass"},
        {"mount_stiffness", "mount.stiffness"},
        {"mount_damping", "mount.damping"},
        {"pushrod_stiffness", "pushrod.stiffness"},
        {"pushrod_damping", "pushrod.damping"},
        {"leakage", "cylinder.leakage_coefficient"},
        {"bleed", "cylinder.bleed_coefficient"},
        {"nominal_pressure", "cylinder.nominal_pressure"},
        {"flow_coefficient", "valve.flow_coefficient"},
        {"supply_pressure", "supply.pressure"},
        {"return_pressure", "supply.return_pressure"},
        {"hydraulic_stiffness", "cylinder.hydraulic_stiffness"},
        {"series_damping", "cylinder.series_damping"},
    };
    for (const char* path : {"PA", "PB", "AT", "BT"}) {
      t[std::string("nominal_flow_") + path] = std::string("valve.nominal_flow_") + path;
      t[std::string("null_leakage_") + path] = std::string("valve.null_leakage_") + path;
    }
    for (const char* field : {"static_force", "coulomb_force", "stribeck_velocity", "viscous_coefficient"}) {
      t[field] = std::string("friction.") + field;
      t[std::string(field) + "_positive"] = std::string("friction.") + field + "_positive";
      t[std::string(field) + "_negative"] = std::string("friction.") + field + "_negative";
    }
    return t;
  }();
  return table;
}

}  // namespace

std::string current_parameter_name(const std::string& model, const std::string& name) {
  static const std::regex table_model("opening_table_(PA|PB|AT|BT)");
  static const std::regex table_entry("(log_increment|spool|opening)_[0-9]+");
  std::smatch path;
  if (std::regex_match(model, path, table_model) && std::regex_match(name, table_entry))
    return "opening_" + path[1].str() + "." + name;
  const auto it = renames().find(name);
  return it == renames().end() ? "" : it->second;
}

std::string parameter_name_suggestion(const std::string& name, const std::vector<std::string>& known,
                                      const std::string& model) {
  auto did_you_mean = [](const std::string& n) { return " (did you mean \"" + n + "\"?)"; };
  if (const std::string near = nearest_name(name, known); !near.empty()) return did_you_mean(near);
  const std::string current = current_parameter_name(model, name);
  if (!current.empty() && std::find(known.begin(), known.end(), current) != known.end())
    return " (its name is now \"" + current + "\": fits name parameters \"component.field\", as the systems do)";
  std::vector<std::string> fields;
  for (const auto& k : known) fields.push_back(k.substr(k.rfind('.') + 1));
  const std::string field = nearest_name(name.substr(name.rfind('.') + 1), fields);
  if (field.empty()) return "";
  return did_you_mean(known[static_cast<std::size_t>(std::find(fields.begin(), fields.end(), field) - fields.begin())]);
}

void translate_legacy_names(ParameterSet* set, std::vector<std::string>* notes) {
  std::string renamed;
  int count = 0;
  for (Parameter& p : set->parameters) {
    const std::string current = current_parameter_name(set->model, p.name);
    if (current.empty() || set->find(current) != nullptr) continue;
    if (count < 4) renamed += (count ? ", " : "") + p.name + " -> " + current;
    ++count;
    p.name = current;
  }
  if (set->correlation.is_object() && set->correlation.contains("names") && set->correlation["names"].is_array())
    for (auto& n : set->correlation["names"])
      if (n.is_string()) {
        const std::string current = current_parameter_name(set->model, n.get<std::string>());
        if (!current.empty()) n = current;
      }
  if (count == 0 || notes == nullptr) return;
  if (count > 4) renamed += ", ... (" + std::to_string(count) + " in all)";
  notes->push_back(set->source_path + ": old parameter names read as the current ones (" + renamed +
                   "); deprecated: a fit writes \"component.field\" names, as the systems declare them");
}

}  // namespace hydroid
