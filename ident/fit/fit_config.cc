#include "ident/fit/fit_config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "ident/core/nearest_name.h"
#include "ident/data/derive_spec.h"
#include "ident/data/units.h"
#include "ident/fit/fit_model.h"
#include "ident/io/input_file.h"
#include "ident/params/legacy_names.h"
#include "models/system/input_hold.h"

namespace hydroid::fit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class Reader {
 public:
  Reader(const JsonDocument& locator) : loc_(locator) {}

  void keys(const json& j, const std::string& pointer, const std::vector<std::string>& allowed) const {
    loc_.require_known_keys(j, pointer, allowed);
  }

  double number(const json& j, const std::string& pointer) const {
    if (!j.is_number()) throw loc_.error(pointer, "expected a number, found " + std::string(j.type_name()));
    const double v = j.get<double>();
    if (!std::isfinite(v)) throw loc_.error(pointer, "expected a finite number");
    return v;
  }
  double positive(const json& j, const std::string& pointer) const {
    const double v = number(j, pointer);
    if (!(v > 0.0)) throw loc_.error(pointer, "expected a number > 0, found " + j.dump());
    return v;
  }
  int count(const json& j, const std::string& pointer, int min) const {
    if (!j.is_number_integer() || j.get<long>() < min)
      throw loc_.error(pointer, "expected an integer >= " + std::to_string(min) + ", found " + j.dump());
    return j.get<int>();
  }
  std::string string(const json& j, const std::string& pointer) const {
    if (!j.is_string()) throw loc_.error(pointer, "expected a string, found " + std::string(j.type_name()));
    return j.get<std::string>();
  }
  std::map<std::string, std::string> string_map(const json& j, const std::string& pointer) const {
    if (!j.is_object()) throw loc_.error(pointer, "expected an object of strings");
    std::map<std::string, std::string> out;
    for (const auto& [k, v] : j.items()) out[k] = string(v, json_pointer(pointer, k));
    return out;
  }

 private:
  const JsonDocument& loc_;
};

std::string resolve(const std::string& config_path, const std::string& path) {
  const fs::path p(path);
  if (p.is_absolute()) return path;
  const fs::path dir = fs::path(config_path).parent_path();
  return (dir / p).lexically_normal().string();
}

/// An entry's "mode", "constant_inputs" and "initial_state" (whole-system fits only; names are
/// checked against the system when the experiment is prepared for it).
ExperimentConditions read_conditions(const Reader& r, const JsonDocument& loc, const json& entry, const std::string& p,
                                     const std::string& model) {
  ExperimentConditions c;
  for (const char* key : {"mode", "constant_inputs", "initial_state"}) {
    if (entry.contains(key) && model != "system")
      throw loc.error(json_pointer(p, key), std::string("\"") + key +
                                                "\" of an experiment is read by whole-system fits (\"model\": \"system\") "
                                                "only; model \"" + model + "\" has no modes or states");
  }
  if (entry.contains("mode")) {
    c.mode = r.string(entry["mode"], json_pointer(p, "mode"));
    if (c.mode.empty()) throw loc.error(json_pointer(p, "mode"), "empty mode (e.g. \"open_loop\" or \"closed_loop\")");
  }
  auto values = [&](const char* key, std::map<std::string, SiQuantity>* into) {
    const std::string at = json_pointer(p, key);
    const json& o = entry[key];
    if (!o.is_object())
      throw loc.error(at, std::string("expected an object for \"") + key + "\": name -> number (SI) or [value, \"unit\"]");
    for (const auto& [name, value] : o.items()) (*into)[name] = read_quantity(value, loc, json_pointer(at, name));
  };
  if (entry.contains("constant_inputs")) values("constant_inputs", &c.constant_inputs);
  if (entry.contains("initial_state")) {
    const json& s = entry["initial_state"];
    if (s.is_string()) {
      if (s.get<std::string>() != "at_rest")
        throw loc.error(json_pointer(p, "initial_state"),
                        "expected \"at_rest\" (the system's consistent initial state at the first sample) or an object "
                        "state -> value, found \"" + s.get<std::string>() + "\"");
    } else if (s.is_object()) {
      values("initial_state", &c.initial_state);
    } else {
      throw loc.error(json_pointer(p, "initial_state"),
                      "expected \"at_rest\" or an object state -> number (SI) or [value, \"unit\"], found " +
                          std::string(s.type_name()));
    }
  }
  return c;
}

std::vector<ExperimentSpec> read_experiments(const Reader& r, const JsonDocument& loc, const json& j,
                                             const std::string& pointer, const std::string& config_path,
                                             const std::string& model) {
  if (!j.is_array() || j.empty()) throw loc.error(pointer, "expected a non-empty array of experiments");
  std::vector<ExperimentSpec> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string p = json_pointer(pointer, i);
    ExperimentSpec e;
    e.pointer = p;
    if (j[i].is_string()) {
      e.given_path = j[i].get<std::string>();
    } else {
      r.keys(j[i], p, {"path", "columns", "units", "hold", "mat_variable", "label", "resample", "derive", "decimate",
                       "mode", "constant_inputs", "initial_state"});
      if (!j[i].contains("path")) throw loc.error(p, "missing \"path\" (the data file, relative to this file)");
      e.given_path = r.string(j[i]["path"], json_pointer(p, "path"));
      // Each entry's key location, for the loader's messages (a column the data file lacks).
      auto given_at = [&](const char* key, const std::map<std::string, std::string>& entries) {
        LoadOptions::GivenAt at;
        at.what = "fit configuration \"" + std::string(key) + "\"";
        for (const auto& [column, value] : entries)
          at.keys[column] = loc.key_at(json_pointer(json_pointer(p, key), column));
        return at;
      };
      if (j[i].contains("columns")) {
        e.options.column_map = r.string_map(j[i]["columns"], json_pointer(p, "columns"));
        e.options.column_map_at = given_at("columns", e.options.column_map);
      }
      if (j[i].contains("units")) {
        e.options.units = r.string_map(j[i]["units"], json_pointer(p, "units"));
        e.options.units_at = given_at("units", e.options.units);
      }
      if (j[i].contains("hold")) {
        e.options.hold = r.string_map(j[i]["hold"], json_pointer(p, "hold"));
        e.options.hold_at = given_at("hold", e.options.hold);
        for (const auto& [column, hold] : e.options.hold) {
          if (!input_hold_from_name(hold))
            throw loc.error(json_pointer(json_pointer(p, "hold"), column),
                            "expected \"zero_order\" (held until the next sample) or \"linear\", found \"" + hold + "\"");
        }
      }
      e.options.processing = parse_signal_processing(j[i], p, loc, "configuration");
      if (j[i].contains("mat_variable"))
        e.options.mat_variable = r.string(j[i]["mat_variable"], json_pointer(p, "mat_variable"));
      e.conditions = read_conditions(r, loc, j[i], p, model);
    }
    if (e.given_path.empty()) throw loc.error(p, "empty experiment path");
    e.path = resolve(config_path, e.given_path);
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace

SiQuantity read_quantity(const nlohmann::json& j, const JsonDocument& locator, const std::string& pointer) {
  const std::string expected = "expected a number (SI) or [value, \"unit\"] (e.g. [200, \"bar\"])";
  if (j.is_number()) {
    const double v = j.get<double>();
    if (!std::isfinite(v)) throw locator.error(pointer, "expected a finite number");
    return {v, ""};
  }
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_string())
    throw locator.error(pointer, expected + ", found " + j.dump());
  const std::string unit = j[1].get<std::string>();
  const UnitScale* scale = find_unit(unit);
  if (scale == nullptr)
    throw locator.error(json_pointer(pointer, 1), "unknown unit \"" + unit + "\"; known units: " + known_unit_names());
  const double v = j[0].get<double>() * scale->factor;
  if (!std::isfinite(v)) throw locator.error(json_pointer(pointer, 0), "expected a finite number");
  return {v, scale->si_unit};
}

FitConfig parse_fit_config(const std::string& text, const std::string& path) {
  FitConfig c;
  c.path = path;
  ParsedJson<json> parsed = parse_json(text, path, {"fit configuration", {}});
  c.json = std::move(parsed.value);
  c.locator = std::move(parsed.document);
  const JsonDocument& loc = c.locator;
  const Reader r(loc);
  const json& j = c.json;
  r.keys(j, "", {"model", "options", "experiments", "validation", "start", "free", "fixed", "signals", "loss",
                 "global", "solver", "profile", "description",
                 // read by hydroid diagnose (ident/diagnosis/candidate_settings.h)
                 "diagnose"});

  if (!j.contains("model")) throw loc.error("", "missing \"model\" (what to fit, e.g. \"friction_force_balance\")");
  c.model = r.string(j["model"], "/model");
  if (j.contains("options")) {
    if (!j["options"].is_object()) throw loc.error("/options", "expected an object of model options");
    c.options = j["options"];
  }
  if (!j.contains("experiments")) throw loc.error("", "missing \"experiments\" (the data to fit)");
  c.experiments = read_experiments(r, loc, j["experiments"], "/experiments", path, c.model);
  if (j.contains("validation")) c.validation = read_experiments(r, loc, j["validation"], "/validation", path, c.model);
  if (j.contains("start")) {
    // "start": "file.json" or a list of "file.json" / {"file": "...", "prefix": "valve.",
    // "strip_prefix": "valve_"}.
    const json& start = j["start"];
    auto entry = [&](const json& e, const std::string& pointer) {
      StartFile f;
      f.pointer = pointer;
      if (e.is_string()) {
        f.path = resolve(path, e.get<std::string>());
      } else if (e.is_object()) {
        r.keys(e, pointer, {"file", "prefix", "strip_prefix"});
        if (!e.contains("file")) throw loc.error(pointer, "a start entry needs \"file\" (a parameter file)");
        f.path = resolve(path, r.string(e["file"], json_pointer(pointer, "file")));
        if (e.contains("prefix")) f.prefix = r.string(e["prefix"], json_pointer(pointer, "prefix"));
        if (e.contains("strip_prefix"))
          f.strip_prefix = r.string(e["strip_prefix"], json_pointer(pointer, "strip_prefix"));
      } else {
        throw loc.error(pointer, "expected a parameter file name or {\"file\": ..., \"prefix\": ...}, found " +
                                     std::string(e.type_name()));
      }
      c.start_files.push_back(f);
    };
    if (start.is_array()) {
      for (std::size_t i = 0; i < start.size(); ++i) entry(start[i], "/start/" + std::to_string(i));
    } else {
      entry(start, "/start");
    }
  }

  std::set<std::string> seen;
  if (j.contains("free")) {
    if (!j["free"].is_object()) throw loc.error("/free", "expected an object: parameter name -> {start, lower, upper, scale}");
    for (const auto& [name, spec] : j["free"].items()) {
      const std::string p = json_pointer("/free", name);
      ParameterSpec ps;
      ps.name = name;
      ps.free = true;
      ps.pointer = p;
      if (spec.is_number()) {
        ps.start = r.number(spec, p);
      } else {
        r.keys(spec, p, {"start", "lower", "upper", "scale"});
        if (spec.contains("start")) ps.start = r.number(spec["start"], json_pointer(p, "start"));
        if (spec.contains("lower")) ps.lower = r.number(spec["lower"], json_pointer(p, "lower"));
        if (spec.contains("upper")) ps.upper = r.number(spec["upper"], json_pointer(p, "upper"));
        if (spec.contains("scale")) ps.scale = r.positive(spec["scale"], json_pointer(p, "scale"));
      }
      if (ps.lower && ps.upper && !(*ps.lower < *ps.upper))
        throw loc.error(json_pointer(p, "upper"), "upper bound " + std::to_string(*ps.upper) +
                                                      " must be greater than lower bound " + std::to_string(*ps.lower));
      if (ps.start && ps.lower && *ps.start < *ps.lower)
        throw loc.error(json_pointer(p, "lower"), "bounds exclude the start value: start " + std::to_string(*ps.start) +
                                                      " < lower " + std::to_string(*ps.lower));
      if (ps.start && ps.upper && *ps.start > *ps.upper)
        throw loc.error(json_pointer(p, "upper"), "bounds exclude the start value: start " + std::to_string(*ps.start) +
                                                      " > upper " + std::to_string(*ps.upper));
      seen.insert(name);
      c.parameters.push_back(ps);
    }
  }
  if (j.contains("fixed")) {
    if (!j["fixed"].is_object()) throw loc.error("/fixed", "expected an object: parameter name -> value (SI)");
    for (const auto& [name, value] : j["fixed"].items()) {
      const std::string p = json_pointer("/fixed", name);
      if (seen.count(name)) throw loc.error(p, "parameter \"" + name + "\" is listed both in \"free\" and \"fixed\"");
      ParameterSpec ps;
      ps.name = name;
      ps.pointer = p;
      ps.start = r.number(value, p);
      c.parameters.push_back(ps);
    }
  }

  if (j.contains("signals")) {
    if (!j["signals"].is_object() || j["signals"].empty())
      throw loc.error("/signals", "expected a non-empty object: signal name -> {sigma, weight}");
    for (const auto& [name, spec] : j["signals"].items()) {
      const std::string p = json_pointer("/signals", name);
      SignalSpec s;
      s.name = name;
      s.pointer = p;
      s.sigma_given = false;
      r.keys(spec, p, {"sigma", "weight", "anti_alias_cutoff"});
      if (spec.contains("sigma")) {
        s.sigma = r.positive(spec["sigma"], json_pointer(p, "sigma"));
        s.sigma_given = true;
      }
      if (spec.contains("weight")) s.weight = r.positive(spec["weight"], json_pointer(p, "weight"));
      if (spec.contains("anti_alias_cutoff")) {
        const std::string at = json_pointer(p, "anti_alias_cutoff");
        if (c.model != "system")
          throw loc.error(at, "\"anti_alias_cutoff\" is read by whole-system fits (\"model\": \"system\") only");
        const SiQuantity f = read_quantity(spec["anti_alias_cutoff"], loc, at);
        if (!f.si_unit.empty() && f.si_unit != "Hz")
          throw loc.error(at, "expected a frequency (a number in Hz or [value, \"Hz\"]), got a unit of " + f.si_unit);
        if (!(f.value > 0.0) || !std::isfinite(f.value)) throw loc.error(at, "expected a corner frequency > 0");
        s.anti_alias_cutoff = f.value;
      }
      c.signals.push_back(s);
    }
  }

  if (j.contains("loss")) {
    const json& l = j["loss"];
    r.keys(l, "/loss", {"type", "scale"});
    const std::string type = l.contains("type") ? r.string(l["type"], "/loss/type") : "squared";
    if (type == "squared")
      c.loss.kind = LossKind::kSquared;
    else if (type == "huber")
      c.loss.kind = LossKind::kHuber;
    else if (type == "cauchy")
      c.loss.kind = LossKind::kCauchy;
    else
      throw loc.error("/loss/type", "unknown loss \"" + type + "\"; expected squared, huber or cauchy");
    if (l.contains("scale")) c.loss.scale = r.positive(l["scale"], "/loss/scale");
  }

  if (j.contains("global")) {
    const json& g = j["global"];
    r.keys(g, "/global", {"method", "starts", "seed", "algorithm", "local", "max_evaluations", "start_iterations"});
    const std::string method = g.contains("method") ? r.string(g["method"], "/global/method") : "multistart";
    if (method == "none")
      c.global.method = GlobalMethod::kNone;
    else if (method == "multistart")
      c.global.method = GlobalMethod::kMultistart;
    else if (method == "nlopt")
      c.global.method = GlobalMethod::kNlopt;
    else
      throw loc.error("/global/method", "unknown global method \"" + method + "\"; expected none, multistart or nlopt");
    if (g.contains("starts")) c.global.starts = r.count(g["starts"], "/global/starts", 1);
    if (g.contains("seed")) c.global.seed = static_cast<unsigned>(r.count(g["seed"], "/global/seed", 0));
    if (g.contains("start_iterations"))
      c.global.start_iterations = r.count(g["start_iterations"], "/global/start_iterations", 1);
    if (g.contains("max_evaluations"))
      c.global.max_evaluations = r.count(g["max_evaluations"], "/global/max_evaluations", 10);
    if (g.contains("algorithm")) {
      c.global.algorithm = r.string(g["algorithm"], "/global/algorithm");
      const std::vector<std::string> known{"GN_CRS2_LM", "GN_DIRECT_L", "G_MLSL_LDS"};
      bool ok = false;
      for (const auto& k : known) ok = ok || k == c.global.algorithm;
      if (!ok) {
        const std::string near = nearest_name(c.global.algorithm, known);
        throw loc.error("/global/algorithm", "unknown NLopt algorithm \"" + c.global.algorithm + "\"" +
                                                 (near.empty() ? "" : " (did you mean \"" + near + "\"?)") +
                                                 "; expected GN_CRS2_LM, GN_DIRECT_L or G_MLSL_LDS");
      }
    }
    if (g.contains("local")) {
      c.global.local = r.string(g["local"], "/global/local");
      if (c.global.local != "ceres" && c.global.local != "LN_BOBYQA")
        throw loc.error("/global/local", "expected \"ceres\" or \"LN_BOBYQA\", found \"" + c.global.local + "\"");
    }
  }

  if (j.contains("solver")) {
    const json& s = j["solver"];
    r.keys(s, "/solver", {"max_iterations", "function_tolerance", "gradient_tolerance", "parameter_tolerance"});
    if (s.contains("max_iterations")) c.solver.max_iterations = r.count(s["max_iterations"], "/solver/max_iterations", 1);
    if (s.contains("function_tolerance"))
      c.solver.function_tolerance = r.positive(s["function_tolerance"], "/solver/function_tolerance");
    if (s.contains("gradient_tolerance"))
      c.solver.gradient_tolerance = r.positive(s["gradient_tolerance"], "/solver/gradient_tolerance");
    if (s.contains("parameter_tolerance"))
      c.solver.parameter_tolerance = r.positive(s["parameter_tolerance"], "/solver/parameter_tolerance");
  }
  if (j.contains("profile")) {
    const json& p = j["profile"];
    r.keys(p, "/profile", {"points", "refine_points"});
    if (p.contains("points")) c.profile.points = r.count(p["points"], "/profile/points", 3);
    if (p.contains("refine_points")) c.profile.refine_points = r.count(p["refine_points"], "/profile/refine_points", 0);
  }
  return c;
}

ParameterSet read_start_file(const StartFile& file, const JsonDocument& locator, std::vector<std::string>* notes) {
  if (!std::filesystem::exists(file.path))
    throw locator.error(file.pointer, "start parameter file not found: " + file.path);
  ParameterSet set;
  try {
    set = read_parameter_set(file.path);
  } catch (const InputError& e) {
    rethrow_naming_key(e, locator, file.pointer, "a start parameter file");
  }
  translate_legacy_names(&set, notes);
  if (file.prefix.empty() && file.strip_prefix.empty()) return set;
  int renamed = 0;
  for (Parameter& p : set.parameters) {
    if (p.name.find('.') != std::string::npos) continue;  // already "component.field"
    const bool strip = !file.strip_prefix.empty() && p.name.rfind(file.strip_prefix, 0) == 0;
    p.name = file.prefix + (strip ? p.name.substr(file.strip_prefix.size()) : p.name);
    ++renamed;
  }
  if (notes != nullptr)
    notes->push_back(format_location(locator.at(file.pointer)) + "at " + file.pointer + ": \"prefix\"/\"strip_prefix\" are deprecated (fits write "
                     "\"component.field\" names, and old names are translated when read); they renamed " +
                     std::to_string(renamed) + " parameter(s) of " + file.path);
  return set;
}

std::optional<ParameterSet> read_start_parameters(const FitConfig& config, std::vector<std::string>* notes) {
  if (config.start_files.empty()) return std::nullopt;
  std::optional<ParameterSet> merged;
  for (const StartFile& f : config.start_files) {
    const ParameterSet set = read_start_file(f, config.locator, notes);
    if (!merged) {
      merged = ParameterSet();
      merged->model = set.model;
    }
    for (const Parameter& p : set.parameters) {
      auto same = [&](const Parameter& q) { return q.name == p.name; };
      const auto existing = std::find_if(merged->parameters.begin(), merged->parameters.end(), same);
      if (existing != merged->parameters.end())
        *existing = p;
      else
        merged->parameters.push_back(p);
    }
    for (const auto& [effect, on] : set.effects) merged->effects[effect] = on;
    for (const auto& d : set.datasets) merged->datasets.push_back(d);
  }
  return merged;
}

void rethrow_naming_key(const InputError& error, const JsonDocument& locator, const std::string& pointer,
                        const std::string& what) {
  // The file's own error (located in it), then which key of the configuration named it.
  std::string key = format_location(locator.at(pointer));  // "config.json:4:12: "
  if (key.size() >= 2) key.resize(key.size() - 2);
  throw InputError(error.where(), std::string(error.what()).substr(format_location(error.where()).size()) + " (" +
                                      what + ", named by \"" + pointer + "\" at " + key + ")");
}

Experiment load_configured_experiment(const ExperimentSpec& spec, const JsonDocument& locator) {
  try {
    return load_experiment(spec.path, spec.options);
  } catch (const InputError& e) {
    if (e.where().file == spec.path && e.where().line == 0) rethrow_naming_key(e, locator, spec.pointer, "the data file");
    throw;
  }
}

FitConfig read_fit_config(const std::string& path) {
  return parse_fit_config(read_input_file(path, "fit configuration", InputFileKind::json), path);
}

nlohmann::json to_json(const FitConfig& config) {
  nlohmann::json j = config.json;
  j["configuration_file"] = config.path;
  return j;
}

}  // namespace hydroid::fit
