#include "ident/generate/generate_spec.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "ident/core/input_error.h"
#include "ident/core/json_document.h"
#include "ident/core/run_failure.h"
#include "ident/data/csv_writer.h"
#include "ident/data/units.h"
#include "ident/generate/random.h"
#include "ident/io/input_file.h"
#include "ident/io/output_file.h"
#include "ident/io/sha256.h"
#include "ident/simulation/simulate_experiment.h"

namespace hydroid {

namespace {

using ojson = nlohmann::ordered_json;

std::string g(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

std::string preview(const ojson& j) {
  std::string text = j.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return std::string(j.type_name()) + " " + text;
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "(none)" : out;
}

/// Typed access to the spec's JSON with file:line:column in every message.
class SpecReader {
 public:
  explicit SpecReader(JsonDocument document) : document_(std::move(document)) {}

  SourceLocation at(const std::string& pointer) const { return document_.at(pointer); }
  SourceLocation key_at(const std::string& pointer) const { return document_.key_at(pointer); }
  [[noreturn]] void fail(const std::string& pointer, const std::string& message) const {
    throw InputError(at(pointer), message + " (at " + (pointer.empty() ? std::string("/") : pointer) + ")");
  }

  void require_object(const ojson& j, const std::string& pointer, const std::string& what) const {
    if (!j.is_object()) fail(pointer, what + ": expected an object, found " + preview(j));
  }
  void check_keys(const ojson& j, const std::string& pointer, const std::vector<std::string>& allowed,
                  const std::string& what) const {
    for (const auto& item : j.items()) {
      bool known = false;
      for (const auto& a : allowed) known = known || a == item.key();
      if (!known) {
        const std::string member = json_pointer(pointer, item.key());
        throw InputError(key_at(member), "unknown key '" + item.key() + "' in " + what + "; expected one of: " +
                                             join(allowed) + " (at " + member + ")");
      }
    }
  }
  double number(const ojson& parent, const std::string& pointer, const std::string& key, const std::string& what,
                std::optional<double> fallback = std::nullopt) const {
    const std::string member = json_pointer(pointer, key);
    if (!parent.contains(key)) {
      if (fallback) return *fallback;
      fail(pointer, what + ": missing required key '" + key + "'");
    }
    const ojson& j = parent.at(key);
    if (!j.is_number()) fail(member, what + ": '" + key + "' must be a number, found " + preview(j));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(member, what + ": '" + key + "' must be finite");
    return v;
  }
  std::string string(const ojson& parent, const std::string& pointer, const std::string& key, const std::string& what,
                     std::optional<std::string> fallback = std::nullopt) const {
    const std::string member = json_pointer(pointer, key);
    if (!parent.contains(key)) {
      if (fallback) return *fallback;
      fail(pointer, what + ": missing required key '" + key + "'");
    }
    const ojson& j = parent.at(key);
    if (!j.is_string()) fail(member, what + ": '" + key + "' must be a string, found " + preview(j));
    return j.get<std::string>();
  }
  std::vector<double> numbers(const ojson& j, const std::string& pointer, const std::string& what) const {
    if (!j.is_array()) fail(pointer, what + ": expected an array of numbers, found " + preview(j));
    std::vector<double> out;
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string element = json_pointer(pointer, i);
      if (!j[i].is_number()) fail(element, what + ": expected a number, found " + preview(j[i]));
      out.push_back(j[i].get<double>());
      if (!std::isfinite(out.back())) fail(element, what + ": must be finite");
    }
    return out;
  }

  const std::string& path() const { return document_.file(); }

 private:
  JsonDocument document_;
};

SignalSpec parse_signal(const SpecReader& r, const ojson& j, const std::string& pointer, const std::string& what,
                        double duration) {
  r.require_object(j, pointer, what);
  const std::string type_name = r.string(j, pointer, "type", what);
  const std::optional<SignalType> type = signal_type_from_name(type_name);
  if (!type) {
    r.fail(json_pointer(pointer, "type"),
           what + ": unknown signal type '" + type_name + "'; known types: " + signal_type_names());
  }
  SignalSpec s;
  s.type = *type;
  std::vector<std::string> keys = {"type", "offset", "limits"};
  auto allow = [&](std::initializer_list<const char*> more) { keys.insert(keys.end(), more.begin(), more.end()); };
  const std::string label = what + " (" + type_name + ")";
  switch (s.type) {
    case SignalType::constant:
      allow({"value"});
      s.value = r.number(j, pointer, "value", label);
      break;
    case SignalType::step:
      allow({"initial", "final", "time"});
      s.initial = r.number(j, pointer, "initial", label, 0.0);
      s.final_value = r.number(j, pointer, "final", label);
      s.time = r.number(j, pointer, "time", label);
      break;
    case SignalType::stair:
    case SignalType::reference:
      allow({"levels", "dwell", "start"});
      if (s.type == SignalType::reference) allow({"ramp"});
      if (!j.contains("levels")) r.fail(pointer, label + ": missing required key 'levels'");
      s.levels = r.numbers(j.at("levels"), json_pointer(pointer, "levels"), label + " levels");
      s.dwell = r.number(j, pointer, "dwell", label);
      s.start = r.number(j, pointer, "start", label, 0.0);
      if (s.type == SignalType::reference) s.ramp = r.number(j, pointer, "ramp", label, 0.0);
      break;
    case SignalType::sine:
      allow({"amplitude", "frequency", "phase"});
      s.amplitude = r.number(j, pointer, "amplitude", label);
      s.frequency = r.number(j, pointer, "frequency", label);
      s.phase = r.number(j, pointer, "phase", label, 0.0);
      break;
    case SignalType::chirp: {
      allow({"amplitude", "f_start", "f_end", "sweep", "start", "duration"});
      s.amplitude = r.number(j, pointer, "amplitude", label);
      s.f_start = r.number(j, pointer, "f_start", label);
      s.f_end = r.number(j, pointer, "f_end", label);
      s.start = r.number(j, pointer, "start", label, 0.0);
      s.duration = r.number(j, pointer, "duration", label, 0.0);
      const std::string sweep = r.string(j, pointer, "sweep", label, std::string("linear"));
      if (sweep != "linear" && sweep != "logarithmic")
        r.fail(json_pointer(pointer, "sweep"), label + ": sweep must be \"linear\" or \"logarithmic\"");
      s.logarithmic = sweep == "logarithmic";
      break;
    }
    case SignalType::multisine:
    case SignalType::pink_noise:
      allow({"amplitude", "f_min", "f_max", "period"});
      s.amplitude = r.number(j, pointer, "amplitude", label);
      s.f_min = r.number(j, pointer, "f_min", label);
      s.f_max = r.number(j, pointer, "f_max", label);
      // Absent: the experiment's duration. Given, it must be a period (0 would mean no harmonic).
      if (j.contains("period")) {
        s.period = r.number(j, pointer, "period", label);
        if (!(s.period > 0.0))
          r.fail(json_pointer(pointer, "period"),
                 label + ": period must be > 0 s, found " + g(s.period) + " (leave it out for the experiment's duration)");
      }
      break;
    case SignalType::sum: {
      allow({"terms"});
      const std::string terms = json_pointer(pointer, "terms");
      if (!j.contains("terms") || !j.at("terms").is_array())
        r.fail(j.contains("terms") ? terms : pointer, label + ": 'terms' must be an array of signals");
      for (std::size_t i = 0; i < j.at("terms").size(); ++i) {
        s.terms.push_back(parse_signal(r, j.at("terms")[i], json_pointer(terms, i),
                                       what + " term " + std::to_string(i), duration));
      }
      break;
    }
  }
  r.check_keys(j, pointer, keys, label);
  s.offset = r.number(j, pointer, "offset", label, 0.0);
  if (j.contains("limits")) {
    const std::string lp = json_pointer(pointer, "limits");
    const std::vector<double> l = r.numbers(j.at("limits"), lp, label + " limits");
    if (l.size() != 2 || !(l[0] < l[1])) r.fail(lp, label + ": limits must be [lo, hi] with lo < hi");
    s.limits = std::make_pair(l[0], l[1]);
  }
  const std::string problem = s.Validate(duration);
  if (!problem.empty()) r.fail(pointer, what + ": " + problem);
  return s;
}

SensorSpec parse_sensor(const SpecReader& r, const ojson& j, const std::string& pointer, const std::string& what) {
  r.require_object(j, pointer, what);
  r.check_keys(j, pointer, {"noise", "offset", "quantisation", "sample_rate"}, what);
  SensorSpec s;
  s.noise = r.number(j, pointer, "noise", what, 0.0);
  s.offset = r.number(j, pointer, "offset", what, 0.0);
  s.quantisation = r.number(j, pointer, "quantisation", what, 0.0);
  // Absent: the dataset's rate. Given, it must be a rate.
  if (j.contains("sample_rate")) {
    s.sample_rate = r.number(j, pointer, "sample_rate", what);
    if (!(s.sample_rate > 0.0))
      r.fail(json_pointer(pointer, "sample_rate"), what + ": sample_rate must be > 0 Hz, found " + g(s.sample_rate) +
                                                       " (leave it out for the dataset's rate)");
  }
  const std::string problem = s.Validate();
  if (!problem.empty()) r.fail(pointer, what + ": " + problem);
  return s;
}

}  // namespace

GenerateSpec parse_generate_spec(const std::string& text, const std::string& path) {
  const ParsedJson<ojson> parsed = parse_ordered_json(text, path, {"generate spec", {}});
  const ojson& j = parsed.value;
  const SpecReader r(parsed.document);
  r.require_object(j, "", "generate spec");
  // Top-level keys: the spec's own, and the structure options of the registered systems (checked
  // against the spec's system in generate_dataset).
  std::vector<std::string> keys = {"name",   "description", "system", "mode",    "parameters",
                                   "effects", "duration",   "sample_rate", "seed", "inputs",
                                   "hold",    "sensors",    "outputs", "simulation"};
  std::vector<std::string> structure_keys;
  for (const SystemEntry* entry : registered_systems())
    for (const StructureOption& o : entry->declaration().structure)
      if (std::find(structure_keys.begin(), structure_keys.end(), o.name) == structure_keys.end())
        structure_keys.push_back(o.name);
  keys.insert(keys.end(), structure_keys.begin(), structure_keys.end());
  r.check_keys(j, "", keys, "generate spec");

  GenerateSpec spec;
  spec.path = path;
  spec.root = {path, 0, 0};
  spec.json = j;
  spec.name = r.string(j, "", "name", "generate spec");
  if (spec.name.empty() || spec.name.find('/') != std::string::npos || spec.name.find('\\') != std::string::npos ||
      spec.name[0] == '.') {
    r.fail("/name", "generate spec: name must be a plain file stem (no folders, not starting with '.')");
  }
  spec.description = r.string(j, "", "description", "generate spec", std::string());
  spec.mode = r.string(j, "", "mode", "generate spec", std::string());
  for (const std::string& option : structure_keys) {
    if (!j.contains(option)) continue;
    spec.structure[option] = r.string(j, "", option, "generate spec");
    spec.structure_locations[option] = r.at("/" + option);
  }
  spec.duration = r.number(j, "", "duration", "generate spec");
  if (!(spec.duration > 0.0)) r.fail("/duration", "generate spec: duration must be > 0 s");
  spec.sample_rate = r.number(j, "", "sample_rate", "generate spec");
  if (!(spec.sample_rate > 0.0)) r.fail("/sample_rate", "generate spec: sample_rate must be > 0 Hz");

  if (!j.contains("seed")) r.fail("", "generate spec: missing required key 'seed' (an integer; same seed, same data)");
  const ojson& seed = j.at("seed");
  if (!seed.is_number_unsigned()) {
    r.fail("/seed", "generate spec: seed must be an integer in [0, 2^64), found " + preview(seed));
  }
  spec.seed = seed.get<std::uint64_t>();

  // Parameters: a file (relative to the spec's folder) or inline SI values.
  std::string file_model;
  if (j.contains("parameters")) {
    const ojson& p = j.at("parameters");
    if (p.is_string()) {
      std::filesystem::path file = p.get<std::string>();
      if (file.is_relative()) file = std::filesystem::path(path).parent_path() / file;
      spec.parameter_file = file.string();
      spec.parameters = read_parameter_set(spec.parameter_file);  // its errors name that file
      file_model = spec.parameters.model;
    } else if (p.is_object()) {
      for (const auto& item : p.items()) {
        const std::string member = json_pointer("/parameters", item.key());
        if (!item.value().is_number() || !std::isfinite(item.value().get<double>()))
          r.fail(member, "generate spec: parameter '" + item.key() + "' must be a finite number (SI), found " +
                             preview(item.value()));
        Parameter parameter;
        parameter.name = item.key();
        parameter.value = item.value().get<double>();
        parameter.location = r.key_at(member);
        spec.parameters.parameters.push_back(parameter);
      }
      spec.parameters.source_path = path;
    } else {
      r.fail("/parameters", "generate spec: parameters must be a parameter file name or an object of SI values, found " +
                                preview(p));
    }
  }
  spec.system = r.string(j, "", "system", "generate spec", file_model);
  spec.system_location = j.contains("system") ? r.at("/system") : r.at("/parameters");
  spec.mode_location = j.contains("mode") ? r.at("/mode") : spec.root;
  if (spec.system.empty()) r.fail("", "generate spec: missing required key 'system' (or a parameter file naming the model)");
  if (!file_model.empty() && file_model != spec.system) {
    r.fail("/system", "generate spec: system '" + spec.system + "' but the parameter file " + spec.parameter_file +
                          " is for model '" + file_model + "'");
  }
  spec.parameters.model = spec.system;

  if (j.contains("effects")) {
    const ojson& e = j.at("effects");
    r.require_object(e, "/effects", "generate spec effects");
    for (const auto& item : e.items()) {
      if (!item.value().is_boolean())
        r.fail(json_pointer("/effects", item.key()),
               "generate spec: effect '" + item.key() + "' must be true or false, found " + preview(item.value()));
      spec.effects[item.key()] = item.value().get<bool>();
    }
    spec.effects_given = true;
    spec.effects_location = r.at("/effects");
  }

  if (!j.contains("inputs")) r.fail("", "generate spec: missing required key 'inputs' (one signal per system input)");
  r.require_object(j.at("inputs"), "/inputs", "generate spec inputs");
  for (const auto& item : j.at("inputs").items()) {
    const std::string member = json_pointer("/inputs", item.key());
    spec.inputs.emplace_back(item.key(),
                             parse_signal(r, item.value(), member, "input '" + item.key() + "'", spec.duration));
    spec.input_locations[item.key()] = r.key_at(member);
  }
  spec.input_locations[""] = r.at("/inputs");

  if (j.contains("hold")) {
    r.require_object(j.at("hold"), "/hold", "generate spec hold");
    for (const auto& item : j.at("hold").items()) {
      const std::string member = json_pointer("/hold", item.key());
      bool input = false;
      for (const auto& [name, signal] : spec.inputs) input = input || name == item.key();
      if (!input) r.fail(member, "generate spec: hold names '" + item.key() + "', which is not one of the inputs");
      const std::optional<InputHold> hold =
          item.value().is_string() ? input_hold_from_name(item.value().get<std::string>()) : std::nullopt;
      if (!hold) {
        r.fail(member, "generate spec: hold of '" + item.key() + "' must be \"zero_order\" or \"linear\", found " +
                           preview(item.value()));
      }
      spec.holds[item.key()] = *hold;
    }
  }

  if (j.contains("sensors")) {
    r.require_object(j.at("sensors"), "/sensors", "generate spec sensors");
    for (const auto& item : j.at("sensors").items()) {
      const std::string member = json_pointer("/sensors", item.key());
      spec.sensors.emplace_back(item.key(), parse_sensor(r, item.value(), member, "sensor '" + item.key() + "'"));
      spec.sensor_locations[item.key()] = r.key_at(member);
    }
  }
  if (j.contains("outputs")) {
    const ojson& o = j.at("outputs");
    if (!o.is_array()) r.fail("/outputs", "generate spec: outputs must be an array of output names");
    for (std::size_t i = 0; i < o.size(); ++i) {
      if (!o[i].is_string())
        r.fail(json_pointer("/outputs", i), "generate spec: output names are strings");
      spec.outputs.push_back(o[i].get<std::string>());
    }
    spec.outputs_location = r.at("/outputs");
  }
  if (j.contains("simulation")) {
    const ojson& s = j.at("simulation");
    r.require_object(s, "/simulation", "generate spec simulation");
    r.check_keys(s, "/simulation", {"integrator", "tolerance", "oversampling", "step"}, "generate spec simulation");
    spec.integrator = integrator_from_name(r.string(s, "/simulation", "integrator", "simulation", std::string("rosenbrock")),
                                           r.at("/simulation/integrator"));
    spec.tolerance = r.number(s, "/simulation", "tolerance", "simulation", 1e-8);
    if (!(spec.tolerance > 0.0 && spec.tolerance < 1.0))
      r.fail("/simulation/tolerance", "simulation: tolerance must be in (0, 1)");
    const double oversampling = r.number(s, "/simulation", "oversampling", "simulation", 10.0);
    if (!(oversampling >= 1.0 && oversampling <= 1000.0 && std::floor(oversampling) == oversampling))
      r.fail("/simulation/oversampling", "simulation: oversampling must be an integer in [1, 1000]");
    spec.oversampling = static_cast<std::size_t>(oversampling);
    spec.step = r.number(s, "/simulation", "step", "simulation", 0.0);
    if (!(spec.step >= 0.0)) r.fail("/simulation/step", "simulation: step must be >= 0 s (0 = automatic)");
  }
  spec.duration_location = r.at("/duration");
  spec.step_location = j.contains("simulation") && j.at("simulation").contains("step") ? r.at("/simulation/step")
                                                                                      : spec.duration_location;
  return spec;
}

GenerateSpec read_generate_spec(const std::string& path) {
  return parse_generate_spec(read_input_file(path, "generate spec", InputFileKind::json), path);
}

double estimated_generate_points(const GenerateSpec& spec) {
  const double fine_rate = spec.sample_rate * static_cast<double>(spec.oversampling);
  const double fine_points = std::floor(spec.duration * spec.sample_rate + 1e-9) * static_cast<double>(spec.oversampling) + 1.0;
  if (spec.integrator == Integrator::rk4 && spec.step > 0.0 && spec.step < 1.0 / fine_rate) {
    // Each fine interval is split into ceil(interval / step) RK4 steps.
    return (fine_points - 1.0) * std::ceil(1.0 / (fine_rate * spec.step) - 1e-9) + 1.0;
  }
  return fine_points;
}

GeneratedDataset generate_dataset(const GenerateSpec& spec) {
  const double points = estimated_generate_points(spec);
  if (!(points <= spec.max_points)) {
    const bool by_step = spec.integrator == Integrator::rk4 && spec.step > 0.0 &&
                         spec.step < 1.0 / (spec.sample_rate * static_cast<double>(spec.oversampling));
    throw InputError(by_step ? spec.step_location : spec.duration_location,
                     "generate spec: " +
                         std::string(by_step ? "duration / step = " + g(spec.duration) + " s / " + g(spec.step) + " s"
                                             : "duration x sample_rate x oversampling = " + g(spec.duration) +
                                                   " s x " + g(spec.sample_rate) + " Hz x " +
                                                   std::to_string(spec.oversampling)) +
                         " needs " + g(points) + " integration points, more than the limit of " + g(spec.max_points) +
                         "; check the spec, or raise the limit with --max-points");
  }
  const SystemEntry& entry = require_system(spec.system, spec.system_location);
  const SystemDeclaration& d = entry.declaration();

  const SourceLocation effects_at =
      spec.effects_given ? spec.effects_location : SourceLocation{spec.parameters.source_path, 0, 0};
  const EffectSet effects = effects_from(d, spec.effects_given ? spec.effects : spec.parameters.effects, effects_at);
  // Structure: the parameter file's, the spec's keys over it.
  StructureChoices structure = spec.parameters.structure;
  for (const auto& [option, choice] : spec.structure) {
    if (const std::string bad = d.structure_problem({{option, choice}}); !bad.empty())
      throw InputError(spec.structure_locations.at(option), "generate spec: " + bad);
    structure[option] = choice;
  }
  if (const std::string bad = d.structure_problem(structure); !bad.empty())
    throw InputError({spec.parameters.source_path, 0, 0}, bad);
  std::unique_ptr<SimulatedSystem> system;
  try {
    system = entry.create(effects, spec.mode, structure);
  } catch (const InputError& e) {
    throw InputError(spec.mode_location, e.what());
  }

  ParameterSet set = spec.parameters;
  if (spec.parameter_file.empty()) {
    for (Parameter& p : set.parameters) {  // inline values are SI in the table's unit
      if (const auto i = d.find_parameter(p.name)) p.unit = d.parameters[*i].unit;
    }
  }
  const std::vector<double> params = flat_parameters(d, set, /*use_defaults=*/true);

  // Inputs: exactly the mode's.
  const ModeInfo& mode = system->mode();
  const SourceLocation inputs_at = spec.input_locations.at("");
  for (const auto& [name, signal] : spec.inputs) {
    bool read = false;
    for (const auto& m : mode.inputs) read = read || m == name;
    if (!read) {
      throw InputError(spec.input_locations.at(name), "input '" + name + "' is not read by system '" + d.name +
                                                          "' in mode " + mode.name + "; it reads: " + join(mode.inputs));
    }
  }
  std::vector<const SignalSpec*> input_specs;
  for (const auto& name : mode.inputs) {
    const SignalSpec* found = nullptr;
    for (const auto& [n, signal] : spec.inputs) {
      if (n == name) found = &signal;
    }
    if (found == nullptr) {
      const auto port = d.input_index(name);
      throw InputError(inputs_at, "system '" + d.name + "' (mode " + mode.name + ") needs input '" + name + "' (" +
                                      d.inputs[port].description + ", " + d.inputs[port].unit +
                                      "); give it a signal under \"inputs\"");
    }
    input_specs.push_back(found);
  }

  // Outputs to write.
  std::vector<std::size_t> outputs;
  if (spec.outputs.empty()) {
    for (std::size_t j = 0; j < d.outputs.size(); ++j) outputs.push_back(j);
  } else {
    for (const auto& name : spec.outputs) {
      const auto j = d.find_output(name);
      if (!j) {
        throw InputError(spec.outputs_location,
                         "system '" + d.name + "' has no output '" + name + "'; its outputs: " + d.output_names());
      }
      outputs.push_back(*j);
    }
  }
  std::set<std::string> channels(mode.inputs.begin(), mode.inputs.end());
  for (std::size_t j : outputs) {
    if (!channels.insert(d.outputs[j].name).second) {
      throw InputError(spec.root, "output '" + d.outputs[j].name + "' has the name of an input or is listed twice");
    }
  }
  for (const auto& [name, sensor] : spec.sensors) {
    if (channels.count(name) == 0) {
      std::vector<std::string> written(channels.begin(), channels.end());
      throw InputError(spec.sensor_locations.at(name), "sensor '" + name + "' is not a written channel; channels: " +
                                                           join(written));
    }
  }

  // Grids: samples k / rate are every `oversampling`-th point of the fine grid j / (rate m).
  const std::size_t m = spec.oversampling;
  const std::size_t samples = static_cast<std::size_t>(std::floor(spec.duration * spec.sample_rate + 1e-9)) + 1;
  const std::size_t fine_count = (samples - 1) * m + 1;
  const double fine_rate = spec.sample_rate * static_cast<double>(m);
  std::vector<double> fine_time(fine_count);
  for (std::size_t i = 0; i < fine_count; ++i) fine_time[i] = static_cast<double>(i) / fine_rate;

  // Inputs: a linear input is the signal on the fine grid, linear between its points; a
  // zero_order input is the signal at the sample times held over each sample period (what a
  // digital controller writes), laid on the fine grid as a staircase that is itself held.
  std::vector<double> sample_time(samples);
  for (std::size_t k = 0; k < samples; ++k) sample_time[k] = fine_time[k * m];
  InputTable table;
  table.time = fine_time;
  for (const PortInfo& port : d.inputs) {
    table.names.push_back(port.name);
    table.values.emplace_back();
    table.holds.push_back(InputHold::linear);
  }
  for (std::size_t i = 0; i < mode.inputs.size(); ++i) {
    const std::size_t port = d.input_index(mode.inputs[i]);
    const std::uint64_t seed = stream_seed(spec.seed, "input:" + mode.inputs[i]);
    if (spec.hold_of(mode.inputs[i]) == InputHold::zero_order) {
      const std::vector<double> at_samples = generate_signal(*input_specs[i], sample_time, spec.duration, seed);
      std::vector<double>& staircase = table.values[port];
      staircase.resize(fine_count);
      for (std::size_t j = 0; j < fine_count; ++j) staircase[j] = at_samples[j / m];
      table.holds[port] = InputHold::zero_order;
    } else {
      table.values[port] = generate_signal(*input_specs[i], fine_time, spec.duration, seed);
    }
  }
  if (const std::string problem = table.Finalize(); !problem.empty()) throw InputError(spec.root, problem);

  SimulationOptions options;
  options.integrator = spec.integrator;
  options.rosenbrock.abs_tolerance = spec.tolerance;
  options.rosenbrock.rel_tolerance = spec.tolerance;
  options.rosenbrock.max_step = 1.0 / spec.sample_rate;
  options.step = spec.step;
  Trajectory<double> trajectory;
  GeneratedDataset out;
  out.name = spec.name;
  out.report = system->simulate(params.data(), table, fine_time, options, &trajectory);
  if (!out.report.status.ok) {
    throw RunFailure("generate " + spec.path + ": " + out.report.status.message);
  }

  // Channels: the mode's inputs (declaration order of the mode), then the outputs.
  auto sensor_for = [&](const std::string& name) {
    for (const auto& [n, s] : spec.sensors) {
      if (n == name) return s;
    }
    return SensorSpec{};
  };
  Experiment& e = out.experiment;
  e.path = spec.name + ".csv";
  e.rig = "simulated";
  e.description = spec.description;
  e.time = sample_time;
  e.uniform_sampling = true;
  e.sample_period = 1.0 / spec.sample_rate;
  auto add_channel = [&](const std::string& name, const std::string& unit, const std::vector<double>& fine) {
    Signal s;
    s.name = name;
    s.si_unit = unit;
    const SensorSpec sensor = sensor_for(name);
    s.values = apply_sensor(sensor, fine_time, fine, m, stream_seed(spec.seed, "sensor:" + name));
    s.noise_std = sensor.effective_noise();
    // Nothing non-finite is written: name the key that made it (sensor, else input, else the model).
    const auto bad = std::find_if(s.values.begin(), s.values.end(), [](double v) { return !std::isfinite(v); });
    if (bad != s.values.end()) {
      const auto k = static_cast<std::size_t>(bad - s.values.begin());
      const std::string where = "sample " + std::to_string(k + 1) + " (t = " + g(sample_time[k]) + " s) of '" + name +
                                "' would be " + g(*bad);
      const bool true_finite = std::all_of(fine.begin(), fine.end(), [](double v) { return std::isfinite(v); });
      if (true_finite && spec.sensor_locations.count(name) != 0) {
        throw InputError(spec.sensor_locations.at(name),
                         "generate spec: sensor '" + name + "' (noise " + g(sensor.noise) + ", offset " +
                             g(sensor.offset) + ", quantisation " + g(sensor.quantisation) + "): " + where +
                             "; expected a sensor whose readings stay within the range of a double");
      }
      if (spec.input_locations.count(name) != 0) {
        throw InputError(spec.input_locations.at(name),
                         "generate spec: input '" + name + "': " + where + "; expected finite signal values");
      }
      throw RunFailure("generate " + spec.path + ": " + where + " (the simulated output is not finite)");
    }
    if (!std::isfinite(s.noise_std)) {
      throw InputError(spec.sensor_locations.at(name), "generate spec: sensor '" + name +
                                                           "': effective noise is not finite");
    }
    e.signals.push_back(std::move(s));
  };
  for (const auto& name : mode.inputs) {
    const std::size_t port = d.input_index(name);
    add_channel(name, d.inputs[port].unit, table.values[port]);
    e.signals.back().hold = spec.hold_of(name);
  }
  for (std::size_t j : outputs) add_channel(d.outputs[j].name, d.outputs[j].unit, trajectory.output_signal(j));

  const std::string reference = "hydroid generate " + spec.path + " (system " + d.name + ", mode " + mode.name +
                                ", seed " + std::to_string(spec.seed) + ")";
  CsvWriteOptions csv;
  csv.comments = {"synthetic experiment '" + spec.name + "': " + reference,
                  "simulated with " + describe(out.report) + " on a grid " + std::to_string(m) +
                      "x finer than the samples; sensors applied after; truth in " + spec.name + ".truth.json"};
  out.csv_text = format_csv(e, csv);

  ojson sidecar;
  sidecar["description"] = spec.description.empty() ? "synthetic experiment " + spec.name : spec.description;
  sidecar["rig"] = "simulated";
  sidecar["reference"] = reference;
  sidecar["notes"] = "generated data: the simulation used the Rosenbrock reference (or the integrator named in the "
                     "spec) on a finer grid than fits use; noise is the effective sensor standard deviation "
                     "sqrt(noise^2 + quantisation^2/12), SI";
  ojson units = ojson::object(), noise = ojson::object();
  for (const Signal& s : e.signals) {
    if (find_unit(s.si_unit) != nullptr) units[s.name] = s.si_unit;
    if (s.noise_std > 0.0) noise[s.name] = s.noise_std;
  }
  sidecar["units"] = units;
  sidecar["noise"] = noise;
  ojson holds = ojson::object();
  for (const auto& name : mode.inputs) holds[name] = input_hold_name(spec.hold_of(name));
  sidecar["hold"] = holds;
  out.sidecar_text = sidecar.dump(2) + "\n";

  ParameterSet truth = make_parameter_set(d.name, d.parameters.data(), d.parameters.size());
  truth.created.clear();  // byte-identical output for the same spec and seed
  for (std::size_t i = 0; i < d.parameters.size(); ++i) truth.set(d.parameters[i].name, params[i], d.parameters[i].unit);
  for (const EffectInfo& info : d.effects) truth.effects[effect_name(info.effect)] = effects.has(info.effect);
  truth.structure = system->structure();
  truth.datasets.push_back({spec.name + ".csv", sha256_hex(out.csv_text)});
  nlohmann::json generated;
  generated["spec"] = spec.path;
  generated["name"] = spec.name;
  generated["seed"] = spec.seed;
  generated["mode"] = mode.name;
  generated["duration"] = spec.duration;
  generated["sample_rate"] = spec.sample_rate;
  generated["integrator"] = integrator_name(spec.integrator);
  generated["tolerance"] = spec.tolerance;
  generated["oversampling"] = spec.oversampling;
  generated["inputs"] = nlohmann::json(spec.json.at("inputs"));
  nlohmann::json generated_holds = nlohmann::json::object();
  for (const auto& name : mode.inputs) generated_holds[name] = input_hold_name(spec.hold_of(name));
  generated["hold"] = generated_holds;
  generated["sensors"] = spec.json.contains("sensors") ? nlohmann::json(spec.json.at("sensors"))
                                                       : nlohmann::json::object();
  generated["parameter_file"] = spec.parameter_file;
  truth.fit_configuration = {{"generated_by", generated}};
  out.truth_text = parameter_set_text(truth);
  return out;
}

namespace {
struct GeneratedPaths {
  std::string csv, sidecar, truth;
};
GeneratedPaths generated_paths(const std::string& name, const std::string& directory) {
  const std::filesystem::path dir(directory);
  if (!std::filesystem::is_directory(dir)) {
    throw InputError({directory, 0, 0}, "output directory does not exist (create it first)");
  }
  return {(dir / (name + ".csv")).string(), (dir / (name + ".json")).string(),
          (dir / (name + ".truth.json")).string()};
}
}  // namespace

void check_generated_dataset_outputs(const std::string& name, const std::string& directory, bool force) {
  const GeneratedPaths paths = generated_paths(name, directory);
  check_may_write(paths.csv, force);
  check_may_write(paths.sidecar, force);
  check_may_write(paths.truth, force);
}

void write_generated_dataset(const GeneratedDataset& dataset, const std::string& directory, bool force) {
  check_generated_dataset_outputs(dataset.name, directory, force);
  const auto [csv, sidecar, truth] = generated_paths(dataset.name, directory);
  write_file_atomically(sidecar, dataset.sidecar_text, force);
  write_file_atomically(truth, dataset.truth_text, force);
  write_file_atomically(csv, dataset.csv_text, force);
}

}  // namespace hydroid
