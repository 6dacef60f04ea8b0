#include "ident/system_fit/system_fit.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "ident/core/nearest_name.h"
#include "ident/simulation/system_registry.h"

namespace hydroid::system_fit {
namespace {

std::map<std::string, SystemFitEntry>& registry() {
  static std::map<std::string, SystemFitEntry> entries;
  return entries;
}

InputError located(const JsonDocument& locator, const std::string& pointer, const std::string& message) {
  if (locator.file().empty()) return InputError(message);
  return locator.error(pointer, message);
}

}  // namespace

const char* method_name(Method method) {
  switch (method) {
    case Method::kAutomatic: return "auto";
    case Method::kSingleShooting: return "single_shooting";
    case Method::kMultipleShooting: return "multiple_shooting";
  }
  return "?";
}

std::string SystemFitOptions::Validate() const {
  if (!(segment_duration >= 0.0)) return "segment_duration must be >= 0 (0 = automatic)";
  if (!(continuity_tolerance > 0.0)) return "continuity_tolerance must be > 0";
  if (!(step >= 0.0) || !std::isfinite(step)) return "step must be a finite number >= 0 (0 = automatic)";
  if (!(step_box >= 0.0) || !std::isfinite(step_box)) return "step_box must be a finite number >= 0 (0 = the bounds)";
  if (!(stability_limit > 0.0 && stability_limit <= 2.6)) return "stability_limit must be in (0, 2.6]";
  if (!(divergence_factor > 1.0)) return "divergence_factor must be > 1";
  if (!(divergence_residual > 0.0) || !std::isfinite(divergence_residual)) return "divergence_residual must be finite and > 0";
  if (!(auto_time_constants > 0.0)) return "auto_time_constants must be > 0";
  if (!(lightly_damped_ratio > 0.0 && lightly_damped_ratio < 1.0)) return "lightly_damped_ratio must be in (0, 1)";
  if (!(offset_bound_sigmas > 0.0)) return "offset_bound_sigmas must be > 0";
  if (max_corner_checks < 1) return "max_corner_checks must be >= 1";
  for (const auto& [name, value] : constant_inputs)
    if (!std::isfinite(value)) return "constant input " + name + " must be finite";
  return "";
}

bool register_system_fit(SystemFitEntry entry) {
  auto& entries = registry();
  if (entries.count(entry.name) > 0) throw std::logic_error("system fit '" + entry.name + "' registered twice");
  const std::string name = entry.name;
  entries.emplace(name, std::move(entry));
  return true;
}

const SystemFitEntry* find_system_fit(const std::string& name) {
  builtin_system_anchors();  // links ident/systems/*.cc, whose initialisers register the fits
  const auto it = registry().find(name);
  return it == registry().end() ? nullptr : &it->second;
}

std::string registered_system_fit_names() {
  builtin_system_anchors();  // links ident/systems/*.cc, whose initialisers register the fits
  std::string out;
  for (const auto& [name, entry] : registry()) out += (out.empty() ? "" : ", ") + name;
  return out.empty() ? "(none)" : out;
}

SystemFitOptions parse_system_fit_options(const nlohmann::json& j, const JsonDocument& loc, const std::string& pointer) {
  SystemFitOptions o;
  if (!j.is_object()) throw located(loc, pointer, "expected an object of system-fit options");
  std::vector<std::string> keys{"system", "mode", "effects", "inputs", "offsets", "offset_bound_sigmas", "method",
                                "segment_duration", "continuity_tolerance", "measured_initial_states", "step", "step_box",
                                "stability_limit", "max_corner_checks", "divergence_factor", "divergence_residual",
                                "reject_divergence", "auto_time_constants", "lightly_damped_ratio"};
  // The system's declaration (when registered): its structure options are model options too, and
  // constant inputs given with a unit are checked against its inputs' units.
  const SystemDeclaration* declaration = nullptr;
  if (j.contains("system") && j["system"].is_string())
    if (const SystemFitEntry* entry = find_system_fit(j["system"].get<std::string>());
        entry != nullptr && entry->declaration != nullptr)
      declaration = &entry->declaration();
  if (declaration != nullptr)
    for (const auto& option : declaration->structure) keys.push_back(option.name);
  for (const auto& [key, value] : j.items()) {
    (void)value;
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      const std::string near = nearest_name(key, keys);
      std::string list;
      for (const auto& k : keys) list += " " + k;
      throw located(loc, json_pointer(pointer, key), "unknown system-fit option \"" + key + "\"" +
                                                              (near.empty() ? "" : " (did you mean \"" + near + "\"?)") +
                                                              "; known:" + list);
    }
  }
  auto at = [&](const char* key) { return json_pointer(pointer, key); };
  auto number = [&](const char* key, double& into) {
    if (!j.contains(key)) return;
    if (!j[key].is_number()) throw located(loc, at(key), std::string("expected a number for \"") + key + "\"");
    into = j[key].get<double>();
  };
  auto boolean = [&](const char* key, bool& into) {
    if (!j.contains(key)) return;
    if (!j[key].is_boolean()) throw located(loc, at(key), std::string("expected true or false for \"") + key + "\"");
    into = j[key].get<bool>();
  };
  auto string = [&](const char* key, std::string& into) {
    if (!j.contains(key)) return;
    if (!j[key].is_string()) throw located(loc, at(key), std::string("expected a string for \"") + key + "\"");
    into = j[key].get<std::string>();
  };
  if (!j.contains("system")) throw located(loc, pointer, "a system fit needs \"system\" (the system's name, e.g. \"boom\")");
  string("system", o.system);
  string("mode", o.mode);
  if (j.contains("effects")) {
    const auto& e = j["effects"];
    auto add = [&](const std::string& name, bool on, const std::string& p) {
      const auto effect = effect_from_name(name);
      if (!effect) throw located(loc, p, "unknown effect \"" + name + "\"; effects: " + all_effect_names());
      o.effects.set(*effect, on);
    };
    if (e.is_array()) {
      for (std::size_t k = 0; k < e.size(); ++k) {
        if (!e[k].is_string()) throw located(loc, json_pointer(at("effects"), k), "expected an effect name");
        add(e[k].get<std::string>(), true, json_pointer(at("effects"), k));
      }
    } else if (e.is_object()) {
      for (const auto& [name, on] : e.items()) {
        if (!on.is_boolean()) throw located(loc, json_pointer(at("effects"), name), "expected true or false");
        add(name, on.get<bool>(), json_pointer(at("effects"), name));
      }
    } else {
      throw located(loc, at("effects"), "expected an array of effect names or an object of booleans");
    }
  }
  if (declaration != nullptr) {
    for (const auto& option : declaration->structure) {
      if (!j.contains(option.name)) continue;
      const std::string p = json_pointer(pointer, option.name);
      if (!j[option.name].is_string()) throw located(loc, p, "expected a string (one of the choices) for \"" + option.name + "\"");
      const std::string choice = j[option.name].get<std::string>();
      if (std::find(option.choices.begin(), option.choices.end(), choice) == option.choices.end()) {
        const std::string near = nearest_name(choice, option.choices);
        std::string list;
        for (const auto& c : option.choices) list += " " + c;
        throw located(loc, p, "unknown " + option.name + " \"" + choice + "\"" +
                                  (near.empty() ? "" : " (did you mean \"" + near + "\"?)") + "; choices:" + list);
      }
      o.structure[option.name] = choice;
    }
  }
  if (j.contains("inputs")) {
    if (!j["inputs"].is_object())
      throw located(loc, at("inputs"), "expected an object: input name -> constant, a number (SI) or [value, \"unit\"]");
    for (const auto& [name, value] : j["inputs"].items()) {
      const std::string p = json_pointer(at("inputs"), name);
      const SiQuantity q = fit::read_quantity(value, loc, p);
      if (declaration != nullptr && !q.si_unit.empty())
        if (const auto i = declaration->find_input(name); i && declaration->inputs[*i].unit != q.si_unit)
          throw located(loc, p, "input " + name + " is in " + declaration->inputs[*i].unit + "; the unit given is one of " +
                                    q.si_unit);
      o.constant_inputs[name] = q.value;
    }
  }
  if (j.contains("offsets")) {
    if (!j["offsets"].is_array()) throw located(loc, at("offsets"), "expected an array of output names");
    for (std::size_t k = 0; k < j["offsets"].size(); ++k) {
      if (!j["offsets"][k].is_string()) throw located(loc, json_pointer(at("offsets"), k), "expected an output name");
      o.offsets.push_back(j["offsets"][k].get<std::string>());
    }
  }
  if (j.contains("method")) {
    std::string m;
    string("method", m);
    if (m == "auto")
      o.method = Method::kAutomatic;
    else if (m == "single_shooting")
      o.method = Method::kSingleShooting;
    else if (m == "multiple_shooting")
      o.method = Method::kMultipleShooting;
    else
      throw located(loc, at("method"), "unknown method \"" + m + "\"; expected auto, single_shooting or multiple_shooting");
  }
  number("offset_bound_sigmas", o.offset_bound_sigmas);
  number("segment_duration", o.segment_duration);
  number("continuity_tolerance", o.continuity_tolerance);
  boolean("measured_initial_states", o.measured_initial_states);
  number("step", o.step);
  number("step_box", o.step_box);
  number("stability_limit", o.stability_limit);
  double corners = o.max_corner_checks;
  number("max_corner_checks", corners);
  o.max_corner_checks = static_cast<int>(corners);
  number("divergence_factor", o.divergence_factor);
  number("divergence_residual", o.divergence_residual);
  boolean("reject_divergence", o.reject_divergence);
  number("auto_time_constants", o.auto_time_constants);
  number("lightly_damped_ratio", o.lightly_damped_ratio);
  if (const std::string bad = o.Validate(); !bad.empty()) throw located(loc, pointer, bad);
  return o;
}

SystemFitSetup setup_from_config(const fit::FitConfig& config) {
  SystemFitSetup s;
  if (config.model != "system")
    throw config.locator.error("/model", "a whole-system fit needs \"model\": \"system\" (found \"" + config.model + "\")");
  s.options = parse_system_fit_options(config.options, config.locator, "/options");
  s.parameters = config.parameters;
  s.signals = config.signals;
  s.loss = config.loss;
  s.solver = config.solver;
  s.config_path = config.path;
  s.locator = config.locator;
  s.configuration = fit::to_json(config);
  auto load = [&config](const fit::ExperimentSpec& spec) {
    Experiment e = fit::load_configured_experiment(spec, config.locator);
    e.require_no_time_gaps("a whole-system fit (simulation error)");
    e.conditions = spec.conditions;
    return e;
  };
  for (const auto& e : config.experiments) s.estimation.push_back(load(e));
  for (const auto& e : config.validation) s.validation.push_back(load(e));
  s.start = fit::read_start_parameters(config, &s.notes);
  return s;
}

SystemFitOutcome run_system_fit(const SystemFitSetup& setup) {
  const SystemFitEntry* entry = find_system_fit(setup.options.system);
  if (entry == nullptr)
    throw located(setup.locator, "/options/system", "unknown system \"" + setup.options.system +
                                                        "\" for a system fit; registered: " + registered_system_fit_names());
  return entry->fit(setup);
}

std::string format_system_fit_summary(const SystemFitOutcome& o) {
  const SystemFitReport& r = o.report;
  std::string out;
  out += fmt::format("system fit: {} ({}), record {:.4g} s\n", method_name(r.method), r.method_reason, r.record_duration);
  out += fmt::format("  RK4 step {:.4g} s, {} per sample; {}\n", r.step, r.substeps, r.step_reason);
  if (r.method == Method::kMultipleShooting)
    out += fmt::format("  {} segments of {:.4g} s, linear solver {}, largest continuity defect {:.3g} state scales\n",
                       r.segments, r.segment_duration, r.linear_solver, r.max_continuity_defect);
  else
    out += fmt::format("  linear solver {}\n", r.linear_solver);
  out += fmt::format("  {} iterations, {} residual-only and {} Jacobian block evaluations (Jet<double, {}>, {} pass(es)); "
                     "Jacobian = {:.2f} x one double simulation; {:.0f} bytes/sample; {:.2f} s wall\n",
                     r.iterations, r.double_simulations, r.jet_simulations, r.jet_width, r.jacobian_passes,
                     r.jacobian_cost_ratio, r.bytes_per_sample, r.wall_seconds);
  for (const auto& n : r.notes) out += "  note: " + n + "\n";
  return out + fit::format_fit_summary(o.job, o.result);
}

ParameterSet to_parameter_set(const SystemFitOutcome& o) {
  ParameterSet set = fit::to_parameter_set(o.job, o.result);
  const SystemFitReport& r = o.report;
  nlohmann::json j = {{"method", method_name(r.method)},
                      {"method_reason", r.method_reason},
                      {"step", r.step},
                      {"substeps", r.substeps},
                      {"step_reason", r.step_reason},
                      {"segments", r.segments},
                      {"segment_duration", r.segment_duration},
                      {"linear_solver", r.linear_solver},
                      {"max_continuity_defect", r.max_continuity_defect},
                      {"jet_width", r.jet_width},
                      {"jacobian_cost_ratio", r.jacobian_cost_ratio},
                      {"iterations", r.iterations},
                      {"wall_seconds", r.wall_seconds}};
  if (!set.fit_quality.is_object()) set.fit_quality = nlohmann::json::object();
  set.fit_quality["system_fit"] = j;
  return set;
}

ModeInfo experiment_mode(const SystemDeclaration& d, const Experiment& e, const SystemFitOptions& options,
                         const JsonDocument& locator, const std::string& pointer) {
  const bool own = !e.conditions.mode.empty();
  const std::string& name = own ? e.conditions.mode : options.mode;
  try {
    return d.mode(name);
  } catch (const std::out_of_range&) {
    std::vector<std::string> known;
    for (const auto& m : d.modes) known.push_back(m.name);
    const std::string near = nearest_name(name, known);
    throw located(locator, own ? json_pointer(pointer, "mode") : "/options/mode",
                  (own ? "experiment " + e.path + ": " : std::string()) + "system " + d.name + " has no mode \"" + name +
                      "\"" + (near.empty() ? "" : " (did you mean \"" + near + "\"?)") + "; modes: " + d.mode_names());
  }
}

namespace {

/// `q` checked against the declared `unit` (a plain number is taken as SI).
double in_declared_unit(const SiQuantity& q, const std::string& what, const std::string& unit,
                        const JsonDocument& locator, const std::string& pointer, const std::string& path) {
  if (!q.si_unit.empty() && q.si_unit != unit)
    throw located(locator, pointer, "experiment " + path + ": " + what + " is in " + unit +
                                        "; the unit given converts to " + q.si_unit);
  return q.value;
}

/// Index of `name` among the declared `rows` (inputs or states of system `d`); else InputError at
/// `pointer` ("<context>system boom has no state "thetta" (did you mean "theta"?); its states: ...").
template <typename Rows>
std::size_t declared_index(const Rows& rows, const std::string& kind, const std::string& name, const SystemDeclaration& d,
                           const JsonDocument& locator, const std::string& pointer, const std::string& context) {
  std::vector<std::string> known;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].name == name) return i;
    known.push_back(rows[i].name);
  }
  const std::string near = nearest_name(name, known);
  std::string list;
  for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
  throw located(locator, pointer, context + "system " + d.name + " has no " + kind + " \"" + name + "\"" +
                                      (near.empty() ? "" : " (did you mean \"" + near + "\"?)") + "; its " + kind +
                                      "s: " + list);
}

}  // namespace

PreparedExperiment prepare_experiment(const SystemDeclaration& d, const Experiment& e, const SystemFitOptions& options,
                                      const std::vector<fit::SignalSpec>& signals,
                                      const std::map<std::string, int>& offset_index, const JsonDocument& locator,
                                      const std::string& pointer) {
  PreparedExperiment p;
  p.path = e.path;
  p.mode = experiment_mode(d, e, options, locator, pointer);
  const ModeInfo& mode = p.mode;
  if (e.time.size() < 3)
    throw located(locator, pointer, fmt::format("experiment {} has {} samples; a system fit needs at least 3", e.path, e.time.size()));
  // The experiment's own constants: declared inputs its mode reads, in the input's unit.
  std::map<std::string, double> own_constants;
  for (const auto& [name, q] : e.conditions.constant_inputs) {
    const std::string at = json_pointer(json_pointer(pointer, "constant_inputs"), name);
    const std::size_t i = declared_index(d.inputs, "input", name, d, locator, at, "experiment " + e.path + ": ");
    if (std::find(mode.inputs.begin(), mode.inputs.end(), name) == mode.inputs.end()) {
      std::string reads;
      for (const auto& r : mode.inputs) reads += " " + r;
      throw located(locator, at, "experiment " + e.path + ": input " + name + " is not read in mode " + mode.name +
                                     " (it reads:" + reads + ")");
    }
    own_constants[name] = in_declared_unit(q, "input " + name, d.inputs[i].unit, locator, at, e.path);
  }
  for (const auto& [name, q] : e.conditions.initial_state) {
    const std::string at = json_pointer(json_pointer(pointer, "initial_state"), name);
    const std::size_t i =
        declared_index(d.states, "state", name, d, locator, at, "experiment " + e.path + ": initial_state: ");
    p.initial_state.emplace_back(i, in_declared_unit(q, "state " + name, d.states[i].unit, locator, at, e.path));
  }
  p.time = e.time;
  p.inputs.time = e.time;
  for (const auto& in : d.inputs) {
    p.inputs.names.push_back(in.name);
    p.inputs.holds.push_back(e.hold_of(in.name));
    std::vector<double> column;
    const bool read = std::find(mode.inputs.begin(), mode.inputs.end(), in.name) != mode.inputs.end();
    if (read) {
      if (const auto own = own_constants.find(in.name); own != own_constants.end()) {
        column = {own->second};
      } else if (const Signal* s = e.bind(in.name, "system " + d.name + " (input " + in.name + ": " + in.description +
                                                       ", configuration " + locator.file() + " " + pointer + ")",
                                           in.unit)) {
        column = s->values;
      } else if (const auto c = options.constant_inputs.find(in.name); c != options.constant_inputs.end()) {
        column = {c->second};
      } else {
        std::string have;
        for (const auto& s : e.signals) have += " " + s.name;
        throw located(locator, pointer, "experiment " + e.path + " lacks input " + in.name + " [" + in.unit +
                                            "] that system " + d.name + " (mode " + mode.name +
                                            ") reads; record it, give the experiment its mode (\"mode\") or a constant "
                                            "(\"constant_inputs\": {\"" + in.name + "\": VALUE}), or one for all in "
                                            "\"options\": {\"inputs\": {\"" + in.name + "\": VALUE}}; it has:" + have);
      }
    }
    p.inputs.values.push_back(std::move(column));
  }
  if (const std::string bad = p.inputs.Finalize(); !bad.empty()) throw located(locator, pointer, e.path + ": " + bad);
  for (const auto& s : signals) {
    Channel c;
    c.name = s.name;
    c.output = d.output_index(s.name);
    c.factor = s.weight / s.sigma;
    c.filter_time_constant = anti_alias_time_constant(s.anti_alias_cutoff);
    const auto it = offset_index.find(s.name);
    c.offset_parameter = it == offset_index.end() ? -1 : it->second;
    const Signal* m = e.bind(s.name, "system " + d.name + " (fitted signal, configuration " + locator.file() +
                                         " /signals/" + s.name + ")",
                             d.outputs[c.output].unit);
    if (m == nullptr) {
      std::string have;
      for (const auto& x : e.signals) have += " " + x.name;
      throw located(locator, pointer, "experiment " + e.path + " lacks the fitted signal " + s.name + "; it has:" + have);
    }
    c.measured = m->values;
    p.channels.push_back(std::move(c));
  }
  return p;
}

ModeSummary summarise_modes(const std::vector<std::complex<double>>& eigenvalues, double lightly_damped_ratio) {
  ModeSummary m;
  for (const auto& lambda : eigenvalues) {
    const double modulus = std::abs(lambda);
    if (!(modulus > 0.0) || !std::isfinite(modulus)) continue;
    m.fastest_growth = std::max(m.fastest_growth, lambda.real());
    if (lambda.imag() == 0.0 || lambda.real() >= 0.0) continue;
    const double zeta = -lambda.real() / modulus;
    // A pair with |Re| below 1e-9 |lambda| is numerically marginal (an integrator pair of the
    // linearisation), not a decaying mode: its 1/|Re| is round-off, not a time constant.
    if (zeta < 1e-9) continue;
    if (zeta < lightly_damped_ratio) m.slowest_lightly_damped = std::max(m.slowest_lightly_damped, -1.0 / lambda.real());
  }
  return m;
}

Method choose_method(const SystemFitOptions& options, const ModeSummary& modes, double record, bool start_diverged,
                     std::string* reason) {
  if (options.method != Method::kAutomatic) {
    *reason = "as configured";
    return options.method;
  }
  if (start_diverged) {
    *reason = "automatic: the simulation at the start parameters diverges";
    return Method::kMultipleShooting;
  }
  if (modes.fastest_growth * record > 1.0) {
    *reason = fmt::format("automatic: an unstable mode (Re lambda = {:.3g} 1/s) grows by e^{:.1f} over the {:.3g} s record",
                          modes.fastest_growth, modes.fastest_growth * record, record);
    return Method::kMultipleShooting;
  }
  if (modes.slowest_lightly_damped > 0.0 && record > options.auto_time_constants * modes.slowest_lightly_damped) {
    *reason = fmt::format("automatic: the {:.3g} s record spans {:.0f} > {:.0f} time constants of the slowest lightly-damped "
                          "mode (tau = {:.3g} s)",
                          record, record / modes.slowest_lightly_damped, options.auto_time_constants,
                          modes.slowest_lightly_damped);
    return Method::kMultipleShooting;
  }
  if (modes.slowest_lightly_damped > 0.0)
    *reason = fmt::format("automatic: the {:.3g} s record spans {:.1f} <= {:.0f} time constants of the slowest lightly-damped "
                          "mode (tau = {:.3g} s)",
                          record, record / modes.slowest_lightly_damped, options.auto_time_constants,
                          modes.slowest_lightly_damped);
  else
    *reason = "automatic: no lightly-damped or unstable mode at the start";
  return Method::kSingleShooting;
}

double automatic_segment_duration(const ModeSummary& modes, double record, double sample_period) {
  double duration = modes.slowest_lightly_damped > 0.0 ? 10.0 * modes.slowest_lightly_damped : record / 8.0;
  duration = std::max(duration, 20.0 * sample_period);
  return std::min(duration, 0.5 * record);
}

}  // namespace hydroid::system_fit
