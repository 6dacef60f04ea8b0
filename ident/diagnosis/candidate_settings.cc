// The "diagnose" block of a configuration (candidate_settings.h).

#include "ident/diagnosis/candidate_settings.h"

#include <algorithm>
#include <cmath>

#include "ident/core/input_error.h"
#include "ident/core/nearest_name.h"
#include "ident/params/parameter_set.h"

namespace hydroid::diagnosis {

namespace {
InputError located(const JsonDocument& loc, const std::string& pointer, const std::string& message) {
  if (loc.file().empty()) return InputError("at " + pointer + ": " + message);
  return loc.error(pointer, message);
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}
}  // namespace

CandidateSettings read_candidate_settings(const nlohmann::json& block, const SystemDeclaration& d,
                                          const JsonDocument& loc, const std::string& pointer) {
  CandidateSettings out;
  if (block.is_null()) return out;
  if (!block.is_object()) throw located(loc, pointer, "expected an object {\"candidates\": {EFFECT: {PARAMETER: {...}}}}");
  for (const auto& [key, value] : block.items())
    if (key != "candidates")
      throw located(loc, json_pointer(pointer, key), "unknown key \"" + key + "\" of the diagnose block; known: candidates");
  if (!block.contains("candidates")) return out;
  const std::string cp = json_pointer(pointer, "candidates");
  const nlohmann::json& candidates = block["candidates"];
  if (!candidates.is_object()) throw located(loc, cp, "expected an object of effects: {\"slew_rate_limit\": {...}}");
  for (const auto& [effect_name_text, parameters] : candidates.items()) {
    const std::string ep = json_pointer(cp, effect_name_text);
    const std::optional<Effect> effect = effect_from_name(effect_name_text);
    if (!effect) throw located(loc, ep, "unknown effect \"" + effect_name_text + "\"; effects: " + all_effect_names());
    if (!d.supports(*effect))
      throw located(loc, ep, "system " + d.name + " does not support the effect \"" + effect_name_text + "\"");
    const std::vector<std::string>& own = d.effect_info(*effect)->parameters;
    if (!parameters.is_object())
      throw located(loc, ep, "expected an object of the effect's parameters (" + joined(own) + ")");
    for (const auto& [name, spec] : parameters.items()) {
      const std::string pp = json_pointer(ep, name);
      if (std::find(own.begin(), own.end(), name) == own.end()) {
        const std::string near = nearest_name(name, own);
        throw located(loc, pp, "\"" + name + "\" is not a parameter of " + effect_name_text + " (" + joined(own) + ")" +
                                   (near.empty() ? "" : "; did you mean \"" + near + "\"?"));
      }
      if (!spec.is_object()) throw located(loc, pp, "expected {\"lower\": ..., \"upper\": ..., \"start\": ...} (SI)");
      ParameterSearch s;
      for (const auto& [field, v] : spec.items()) {
        const std::string fp = json_pointer(pp, field);
        if (field != "lower" && field != "upper" && field != "start")
          throw located(loc, fp, "unknown key \"" + field + "\"; known: lower, upper, start");
        if (!v.is_number() || !std::isfinite(v.get<double>()))
          throw located(loc, fp, "expected a finite number (SI, " + std::string(d.parameters[d.parameter_index(name)].unit) + ")");
        (field == "lower" ? s.lower : field == "upper" ? s.upper : s.start) = v.get<double>();
      }
      if (s.lower && s.upper && !(*s.lower < *s.upper))
        throw located(loc, json_pointer(pp, "upper"), "upper must exceed lower");
      if (s.start && ((s.lower && *s.start < *s.lower) || (s.upper && *s.start > *s.upper)))
        throw located(loc, json_pointer(pp, "start"), "start lies outside the configured bounds");
      out[*effect][name] = s;
    }
  }
  return out;
}

}  // namespace hydroid::diagnosis
