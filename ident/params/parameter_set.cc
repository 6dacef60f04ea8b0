#include "ident/params/parameter_set.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "ident/io/input_file.h"
#include "ident/io/output_file.h"
#include "ident/core/json_document.h"
#include "ident/core/nearest_name.h"
#include "ident/core/utc_time.h"
#include "ident/params/unit_string.h"
#include "ident/simulation/parameter_file_check.h"

#ifndef HYDROID_VERSION
#define HYDROID_VERSION "unknown"
#endif

namespace hydroid {
namespace {

using ojson = nlohmann::ordered_json;

const std::vector<std::string> kTopLevelKeys = {
    "hydroid_parameter_file", "model",    "hydroid_version",   "created",     "effects",    "structure",
    "parameters",             "datasets", "fit_configuration", "fit_quality", "correlation"};
const std::vector<std::string> kParameterKeys = {"value", "unit", "free", "standard_error", "lower", "upper",
                                                 "description"};
const std::vector<std::string> kDatasetKeys = {"path", "sha256"};
const std::vector<std::string> kCorrelationKeys = {"names", "matrix"};

// |correlation| may exceed 1 by rounding in the covariance computation; more is a broken file.
constexpr double kCorrelationRoundingSlack = 1e-9;

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

std::string number_text(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

// Validates parsed JSON and builds the set; every message names the file and, when the text is
// known, the line and column of the offending value or key (otherwise its JSON pointer).
class Reader {
 public:
  explicit Reader(JsonDocument document) : file_(document.file()), document_(std::move(document)) {}

  ParameterSet read(const ojson& j) const {
    if (!j.is_object()) {
      fail("", "expected a JSON object {\"hydroid_parameter_file\": 1, \"model\": ..., \"parameters\": {...}}"
               " at the top level, found " + std::string(j.type_name()));
    }
    for (const auto& item : j.items()) {
      if (std::find(kTopLevelKeys.begin(), kTopLevelKeys.end(), item.key()) == kTopLevelKeys.end()) {
        fail_at_key(json_pointer("", item.key()),
                    "unknown key \"" + item.key() + "\" (a parameter file has only: " + joined(kTopLevelKeys) + ")");
      }
    }

    if (!j.contains("hydroid_parameter_file")) {
      fail("", "missing \"hydroid_parameter_file\": " + std::to_string(kParameterFileVersion) +
                   " (the format version); is this a hydroid parameter file?");
    }
    const ojson& version = j.at("hydroid_parameter_file");
    if (!version.is_number_integer()) {
      fail("/hydroid_parameter_file", "expected the integer " + std::to_string(kParameterFileVersion) +
                                          " for \"hydroid_parameter_file\", found " + version.type_name());
    }
    if (version.get<long long>() != kParameterFileVersion) {
      fail("/hydroid_parameter_file", "unsupported parameter file format version " + version.dump() +
                                          " (this hydroid reads version " +
                                          std::to_string(kParameterFileVersion) + ")");
    }

    ParameterSet set;
    set.source_path = file_;
    if (!j.contains("model")) fail("", "missing \"model\" (the system or component the parameters are for)");
    set.model = string_at(j.at("model"), "/model", "", "model");
    if (set.model.empty()) fail("/model", "\"model\" is empty (name the system or component, e.g. \"boom\")");
    if (j.contains("hydroid_version")) {
      set.hydroid_version = string_at(j.at("hydroid_version"), "/hydroid_version", "", "hydroid_version");
    }
    if (j.contains("created")) set.created = string_at(j.at("created"), "/created", "", "created");
    if (j.contains("effects")) set.effects = effects(j.at("effects"));
    if (j.contains("structure")) set.structure = structure(j.at("structure"));
    if (!j.contains("parameters")) fail("", "missing \"parameters\" (an object: {\"name\": {\"value\": ..., \"unit\": ...}})");
    set.parameters = parameters(j.at("parameters"));
    if (j.contains("datasets")) set.datasets = datasets(j.at("datasets"));
    if (j.contains("fit_configuration")) set.fit_configuration = j.at("fit_configuration");
    if (j.contains("fit_quality")) set.fit_quality = j.at("fit_quality");
    if (j.contains("correlation")) set.correlation = correlation(j.at("correlation"), set);
    return set;
  }

 private:
  SourceLocation locate(const std::string& pointer, bool key) const {
    return key ? document_.key_at(pointer) : document_.at(pointer);
  }

  [[noreturn]] void fail_located(const std::string& pointer, bool key, const std::string& message) const {
    const SourceLocation where = locate(pointer, key);
    if (where.line > 0) throw InputError(where, message);
    // No text (a JSON value built in memory): the JSON pointer says where.
    throw InputError(where, "at " + (pointer.empty() ? std::string("/") : pointer) + ": " + message);
  }
  [[noreturn]] void fail(const std::string& pointer, const std::string& message) const {
    fail_located(pointer, false, message);
  }
  [[noreturn]] void fail_at_key(const std::string& pointer, const std::string& message) const {
    fail_located(pointer, true, message);
  }

  void check_keys(const ojson& object, const std::string& pointer, const std::vector<std::string>& allowed,
                  const std::string& context) const {
    for (const auto& item : object.items()) {
      if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end()) {
        fail_at_key(json_pointer(pointer, item.key()),
                    context + "unknown key \"" + item.key() + "\" (allowed: " + joined(allowed) + ")");
      }
    }
  }

  std::string string_at(const ojson& v, const std::string& pointer, const std::string& context,
                        const std::string& key) const {
    if (!v.is_string()) fail(pointer, context + "expected a string for \"" + key + "\", found " + v.type_name());
    return v.get<std::string>();
  }

  double number_at(const ojson& v, const std::string& pointer, const std::string& context,
                   const std::string& key) const {
    if (!v.is_number()) fail(pointer, context + "expected a number for \"" + key + "\", found " + v.type_name());
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(pointer, context + "\"" + key + "\" is not finite (" + number_text(x) + ")");
    return x;
  }

  bool boolean_at(const ojson& v, const std::string& pointer, const std::string& context,
                  const std::string& key) const {
    if (!v.is_boolean()) {
      fail(pointer, context + "expected true or false for \"" + key + "\", found " + v.type_name());
    }
    return v.get<bool>();
  }

  std::map<std::string, bool> effects(const ojson& e) const {
    if (!e.is_object()) {
      fail("/effects", "expected an object {\"effect_name\": true|false, ...} for \"effects\", found " +
                           std::string(e.type_name()));
    }
    std::map<std::string, bool> out;
    for (const auto& item : e.items()) {
      const std::string pointer = json_pointer("/effects", item.key());
      if (item.key().empty()) fail_at_key(pointer, "empty effect name");
      if (!item.value().is_boolean()) {
        fail(pointer, "effect '" + item.key() + "': expected true or false, found " + item.value().type_name());
      }
      out[item.key()] = item.value().get<bool>();
    }
    return out;
  }

  std::map<std::string, std::string> structure(const ojson& e) const {
    if (!e.is_object()) {
      fail("/structure", "expected an object {\"option\": \"choice\", ...} for \"structure\", found " +
                             std::string(e.type_name()));
    }
    std::map<std::string, std::string> out;
    for (const auto& item : e.items()) {
      const std::string pointer = json_pointer("/structure", item.key());
      if (item.key().empty()) fail_at_key(pointer, "empty structure option name");
      if (!item.value().is_string()) {
        fail(pointer, "structure option '" + item.key() + "': expected a string (the choice), found " +
                          item.value().type_name());
      }
      out[item.key()] = item.value().get<std::string>();
    }
    return out;
  }

  std::vector<Parameter> parameters(const ojson& ps) const {
    if (!ps.is_object()) {
      fail("/parameters", "expected an object {\"name\": {\"value\": ..., \"unit\": ...}, ...} for \"parameters\","
                          " found " + std::string(ps.type_name()));
    }
    std::vector<Parameter> out;
    for (const auto& item : ps.items()) {
      const std::string& name = item.key();
      const std::string pointer = json_pointer("/parameters", name);
      if (name.empty()) fail_at_key(pointer, "empty parameter name");
      const std::string context = "parameter '" + name + "': ";
      const ojson& p = item.value();
      if (!p.is_object()) {
        fail(pointer, context + "expected an object {\"value\": ..., \"unit\": ...}, found " + p.type_name());
      }
      check_keys(p, pointer, kParameterKeys, context);

      Parameter parameter;
      parameter.name = name;
      parameter.location = locate(pointer, true);
      if (!p.contains("value")) fail(pointer, context + "missing \"value\" (a number in SI units)");
      parameter.value = number_at(p.at("value"), pointer + "/value", context, "value");
      if (!p.contains("unit")) {
        fail(pointer, context + "missing \"unit\" (the SI unit string of the model's table, \"-\" if dimensionless)");
      }
      parameter.unit = string_at(p.at("unit"), pointer + "/unit", context, "unit");
      if (p.contains("free")) parameter.free = boolean_at(p.at("free"), pointer + "/free", context, "free");
      if (p.contains("standard_error")) {
        const double se = number_at(p.at("standard_error"), pointer + "/standard_error", context, "standard_error");
        if (se < 0.0) {
          fail(pointer + "/standard_error", context + "\"standard_error\" must be >= 0, found " + number_text(se));
        }
        parameter.standard_error = se;
      }
      if (p.contains("lower")) parameter.lower = number_at(p.at("lower"), pointer + "/lower", context, "lower");
      if (p.contains("upper")) parameter.upper = number_at(p.at("upper"), pointer + "/upper", context, "upper");
      if (parameter.lower && parameter.upper && *parameter.lower > *parameter.upper) {
        fail(pointer + "/lower", context + "\"lower\" (" + number_text(*parameter.lower) + ") is greater than \"upper\" (" +
                                     number_text(*parameter.upper) + ")");
      }
      if ((parameter.lower && parameter.value < *parameter.lower) ||
          (parameter.upper && parameter.value > *parameter.upper)) {
        fail(pointer + "/value", context + "value " + number_text(parameter.value) + " is outside its bounds [" +
                                     (parameter.lower ? number_text(*parameter.lower) : "-inf") + ", " +
                                     (parameter.upper ? number_text(*parameter.upper) : "inf") + "] " +
                                     parameter.unit + " (\"lower\", \"upper\")");
      }
      if (p.contains("description")) {
        parameter.description = string_at(p.at("description"), pointer + "/description", context, "description");
      }
      out.push_back(std::move(parameter));
    }
    return out;
  }

  std::vector<DatasetReference> datasets(const ojson& ds) const {
    if (!ds.is_array()) {
      fail("/datasets", "expected an array [{\"path\": ..., \"sha256\": ...}, ...] for \"datasets\", found " +
                            std::string(ds.type_name()));
    }
    std::vector<DatasetReference> out;
    for (std::size_t i = 0; i < ds.size(); ++i) {
      const std::string pointer = "/datasets/" + std::to_string(i);
      const std::string context = "dataset " + std::to_string(i + 1) + ": ";
      const ojson& d = ds[i];
      if (!d.is_object()) fail(pointer, context + "expected an object {\"path\": ..., \"sha256\": ...}, found " + d.type_name());
      check_keys(d, pointer, kDatasetKeys, context);
      DatasetReference ref;
      if (!d.contains("path")) fail(pointer, context + "missing \"path\"");
      ref.path = string_at(d.at("path"), pointer + "/path", context, "path");
      if (ref.path.empty()) fail(pointer + "/path", context + "\"path\" is empty");
      if (!d.contains("sha256")) fail(pointer, context + "missing \"sha256\" (the data file's content hash)");
      ref.sha256 = string_at(d.at("sha256"), pointer + "/sha256", context, "sha256");
      if (ref.sha256.size() != 64 || ref.sha256.find_first_not_of("0123456789abcdef") != std::string::npos) {
        fail(pointer + "/sha256", context + "expected 64 lower-case hexadecimal digits for \"sha256\", found \"" +
                                      ref.sha256 + "\"");
      }
      out.push_back(std::move(ref));
    }
    return out;
  }

  nlohmann::json correlation(const ojson& c, const ParameterSet& set) const {
    if (c.is_null()) return nullptr;
    const std::string context = "correlation: ";
    if (!c.is_object()) {
      fail("/correlation", context + "expected an object {\"names\": [...], \"matrix\": [[...]]} or null, found " +
                               c.type_name());
    }
    check_keys(c, "/correlation", kCorrelationKeys, context);
    if (!c.contains("names")) fail("/correlation", context + "missing \"names\"");
    if (!c.contains("matrix")) fail("/correlation", context + "missing \"matrix\"");
    const ojson& names = c.at("names");
    if (!names.is_array()) fail("/correlation/names", context + "expected an array of parameter names for \"names\", found " + names.type_name());
    std::set<std::string> seen;
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string pointer = "/correlation/names/" + std::to_string(i);
      const std::string name = string_at(names[i], pointer, context, "names");
      if (set.find(name) == nullptr) fail(pointer, context + "'" + name + "' is not a parameter of this file");
      if (!seen.insert(name).second) fail(pointer, context + "'" + name + "' appears twice in \"names\"");
    }
    const ojson& matrix = c.at("matrix");
    const std::size_t n = names.size();
    if (!matrix.is_array() || matrix.size() != n) {
      fail("/correlation/matrix", context + "expected \"matrix\" as an array of " + std::to_string(n) +
                                      " rows (one per name), found " +
                                      (matrix.is_array() ? std::to_string(matrix.size()) + " rows" : matrix.type_name()));
    }
    for (std::size_t r = 0; r < n; ++r) {
      const std::string row_pointer = "/correlation/matrix/" + std::to_string(r);
      const ojson& row = matrix[r];
      if (!row.is_array() || row.size() != n) {
        fail(row_pointer, context + "row " + std::to_string(r + 1) + ": expected an array of " + std::to_string(n) +
                              " numbers, found " + (row.is_array() ? std::to_string(row.size()) + " entries" : row.type_name()));
      }
      for (std::size_t k = 0; k < n; ++k) {
        if (row[k].is_null()) continue;  // not available (a covariance that could not be computed)
        const std::string pointer = row_pointer + "/" + std::to_string(k);
        const double x = number_at(row[k], pointer, context, "matrix");
        if (std::abs(x) > 1.0 + kCorrelationRoundingSlack) {
          fail(pointer, context + "entry " + number_text(x) + " is outside [-1, 1]");
        }
      }
    }
    return c;
  }

  std::string file_;
  JsonDocument document_;
};

}  // namespace

const Parameter* ParameterSet::find(const std::string& name) const {
  for (const auto& p : parameters) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

double ParameterSet::value(const std::string& name) const {
  const Parameter* p = find(name);
  if (p == nullptr) {
    std::vector<std::string> names;
    for (const auto& q : parameters) names.push_back(q.name);
    const std::string nearest = nearest_name(name, names);
    throw InputError({source_path, 0, 0}, "parameter '" + name + "' is missing (model '" + model + "'" +
                                              (nearest.empty() ? "" : "; nearest name in the file: '" + nearest + "'") +
                                              ")");
  }
  return p->value;
}

void ParameterSet::set(const std::string& name, double value, const std::string& unit) {
  for (auto& p : parameters) {
    if (p.name == name) {
      p.value = value;
      p.unit = unit;
      return;
    }
  }
  Parameter p;
  p.name = name;
  p.value = value;
  p.unit = unit;
  parameters.push_back(std::move(p));
}

bool ParameterSet::effect(const std::string& name) const {
  const auto it = effects.find(name);
  return it != effects.end() && it->second;
}

nlohmann::ordered_json to_json(const ParameterSet& set) {
  ojson j;
  j["hydroid_parameter_file"] = kParameterFileVersion;
  j["model"] = set.model;
  if (!set.hydroid_version.empty()) j["hydroid_version"] = set.hydroid_version;
  if (!set.created.empty()) j["created"] = set.created;
  j["effects"] = ojson::object();
  for (const auto& [name, on] : set.effects) j["effects"][name] = on;
  if (!set.structure.empty()) {
    j["structure"] = ojson::object();
    for (const auto& [name, choice] : set.structure) j["structure"][name] = choice;
  }
  j["parameters"] = ojson::object();
  for (const auto& p : set.parameters) {
    ojson e;
    e["value"] = p.value;
    e["unit"] = p.unit;
    e["free"] = p.free;
    // A non-finite standard error means "not available" and an infinite bound "no bound": both are
    // written as absent (JSON has no inf or NaN; nlohmann would write null, which reads back as an error).
    if (p.standard_error && std::isfinite(*p.standard_error)) e["standard_error"] = *p.standard_error;
    if (p.lower && std::isfinite(*p.lower)) e["lower"] = *p.lower;
    if (p.upper && std::isfinite(*p.upper)) e["upper"] = *p.upper;
    if (!p.description.empty()) e["description"] = p.description;
    j["parameters"][p.name] = std::move(e);
  }
  j["datasets"] = ojson::array();
  for (const auto& d : set.datasets) j["datasets"].push_back({{"path", d.path}, {"sha256", d.sha256}});
  if (!set.fit_configuration.is_null()) j["fit_configuration"] = set.fit_configuration;
  if (!set.fit_quality.is_null()) j["fit_quality"] = set.fit_quality;
  if (!set.correlation.is_null()) j["correlation"] = set.correlation;
  return j;
}

ParameterSet parameter_set_from_json(const nlohmann::ordered_json& j, const std::string& source_path) {
  return Reader(JsonDocument(source_path)).read(j);
}

ParameterSet parameter_set_from_json(const nlohmann::json& j, const std::string& source_path) {
  return parameter_set_from_json(ojson(j), source_path);
}

ParameterSet parameter_set_from_text(const std::string& text, const std::string& source_path) {
  const ParsedJson<ojson> parsed =
      parse_ordered_json(text, source_path, {"parameter file", {{"/parameters", "parameter"}}});
  return Reader(parsed.document).read(parsed.value);
}

ParameterSet read_parameter_set(const std::string& path) {
  ParameterSet set = parameter_set_from_text(read_input_file(path, "parameter file", InputFileKind::json), path);
  check_parameter_set(set);
  return set;
}

std::string parameter_set_text(const ParameterSet& set) {
  try {
    return to_json(set).dump(2) + "\n";
  } catch (const nlohmann::json::type_error& e) {
    throw InputError({set.source_path, 0, 0}, std::string("parameter set has text that is not valid UTF-8: ") + e.what());
  }
}

void write_parameter_set(const ParameterSet& set, const std::string& path, bool force) {
  check_may_write(path, force);
  // Never write what the reader would reject: repeated names (a JSON object would silently keep
  // one of them) and everything Reader checks.
  std::set<std::string> names;
  for (const auto& p : set.parameters) {
    if (!names.insert(p.name).second) throw InputError({path, 0, 0}, "not written: duplicate parameter '" + p.name + "'");
  }
  try {
    parameter_set_from_json(to_json(set), "");
  } catch (const InputError& e) {
    throw InputError({path, 0, 0}, std::string("not written, the parameter set is invalid: ") + e.what());
  }
  write_file_atomically(path, parameter_set_text(set), force);
}

ParameterSet make_parameter_set(const std::string& model, const ParameterInfo* rows, std::size_t n) {
  ParameterSet set;
  set.model = model;
  set.hydroid_version = HYDROID_VERSION;
  set.created = iso8601_utc_now();
  for (std::size_t i = 0; i < n; ++i) {
    const ParameterInfo& row = rows[i];
    if (row.name == nullptr || *row.name == '\0') {
      throw std::logic_error("parameter table of '" + model + "': row " + std::to_string(i + 1) + " has no name");
    }
    if (set.find(row.name) != nullptr) {
      throw std::logic_error("parameter table of '" + model + "': '" + row.name + "' appears twice");
    }
    Parameter p;
    p.name = row.name;
    p.value = row.default_value;
    p.unit = row.unit != nullptr ? row.unit : "";
    if (std::isfinite(row.lower)) p.lower = row.lower;  // an infinite end of the domain: no bound
    if (std::isfinite(row.upper)) p.upper = row.upper;
    p.description = row.description != nullptr ? row.description : "";
    set.parameters.push_back(std::move(p));
  }
  return set;
}

void check_against_table(const ParameterSet& set, const ParameterInfo* rows, std::size_t n) {
  std::vector<std::string> known;
  for (std::size_t i = 0; i < n; ++i) known.push_back(rows[i].name);
  std::vector<std::pair<SourceLocation, std::string>> problems;
  for (const auto& p : set.parameters) {
    const SourceLocation where = p.location.file.empty() && p.location.line == 0
                                     ? SourceLocation{set.source_path, 0, 0}
                                     : p.location;
    const ParameterInfo* row = nullptr;
    for (std::size_t i = 0; i < n; ++i) {
      if (p.name == rows[i].name) row = &rows[i];
    }
    if (row == nullptr) {
      const std::string nearest = nearest_name(p.name, known);
      problems.push_back({where, "unknown parameter '" + p.name + "' for model '" + set.model + "'" +
                                     (known.empty()      ? " (the model has no parameters)"
                                      : nearest.empty() ? " (no known name is close to it)"
                                                        : " (nearest known name: '" + nearest + "')")});
      continue;
    }
    if (!same_unit(p.unit, row->unit)) {
      problems.push_back({where, "parameter '" + p.name + "': unit \"" + p.unit + "\", but model '" + set.model +
                                     "' expects \"" + row->unit +
                                     "\" (parameter files are SI only and are not converted: convert the value"
                                     " and write the model's unit)"});
    }
    if (p.value < row->lower || p.value > row->upper) {
      problems.push_back({where, "parameter '" + p.name + "': value " + number_text(p.value) +
                                     " is outside the model's domain [" + number_text(row->lower) + ", " +
                                     number_text(row->upper) + "] " + row->unit});
    }
  }
  if (problems.empty()) return;
  std::string message = problems.front().second;
  for (std::size_t i = 1; i < problems.size(); ++i) {
    message += "\n" + format_location(problems[i].first) + problems[i].second;
  }
  throw InputError(problems.front().first, message);
}

}  // namespace hydroid
