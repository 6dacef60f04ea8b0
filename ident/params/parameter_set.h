#pragma once
// A parameter set: what a fit writes and what a simulation or a later fit reads (start values).
// JSON on disk (README "Parameter files"); every value SI with its unit.

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace hydroid {

struct Parameter {
  std::string name;                     ///< as in the model's parameter table
  double value = 0.0;                   ///< SI
  std::string unit;                     ///< SI unit string from the table
  bool free = false;                    ///< true if it was estimated by the fit that wrote the file
  std::optional<double> standard_error; ///< SI, when estimated
  std::optional<double> lower;          ///< fit bound, SI
  std::optional<double> upper;          ///< fit bound, SI
};

struct DatasetReference {
  std::string path;
  std::string sha256;
};

struct ParameterSet {
  std::string model;                      ///< system or component fitted: "boom", "actuator", "friction", ...
  std::vector<Parameter> parameters;
  std::map<std::string, bool> effects;    ///< effect switches (transport_delay, coulomb_friction, ...)

  // Provenance and quality.
  std::string hydroid_version;
  std::string created;                    ///< ISO 8601 UTC
  std::vector<DatasetReference> datasets;
  nlohmann::json fit_configuration;       ///< the configuration that produced it (null if none)
  nlohmann::json fit_quality;             ///< per experiment and signal metrics (null if none)
  nlohmann::json correlation;             ///< {"names": [...], "matrix": [[...]]} (null if none)

  const Parameter* find(const std::string& name) const;
  /// Value of `name`; throws InputError naming `source_path` and the parameter when missing.
  double value(const std::string& name) const;
  void set(const std::string& name, double value, const std::string& unit);
  bool effect(const std::string& name) const;  ///< false when absent

  std::string source_path;                ///< file it was read from, for messages
};

nlohmann::json to_json(const ParameterSet& set);
/// Throws InputError naming `source_path` and the JSON pointer of what is wrong.
ParameterSet parameter_set_from_json(const nlohmann::json& j, const std::string& source_path);

ParameterSet read_parameter_set(const std::string& path);
void write_parameter_set(const ParameterSet& set, const std::string& path, bool force);

}  // namespace hydroid
