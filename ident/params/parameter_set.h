#pragma once
// A parameter set: what a fit writes and what a simulation or a later fit reads (start values).
// JSON on disk (README "Parameter files"); every value SI with its unit.
//
// File layout (format version 1; keys in this order when written, unknown keys are an error):
//
//   {"hydroid_parameter_file": 1,                 required, the format version
//    "model": "boom",                              required, non-empty
//    "hydroid_version": "0.1.0", "created": "2026-12-12T21:00:00Z",   optional strings
//    "effects": {"coulomb_friction": true, ...},   optional, booleans
//    "structure": {"opening_interpolation": "linear"},   optional, strings: the system's structure
//                                                  options (models/system/declaration.h), written by
//                                                  fits with every declared option's choice
//    "parameters": {                               required; an object whose member order IS the
//      "valve.natural_frequency":                  parameter order (kept on read and write)
//        {"value": 40.5, "unit": "rad/s",          required: finite number (SI), SI unit string
//         "free": true,                            optional, default false
//         "standard_error": 0.3,                   optional, >= 0
//         "lower": 5, "upper": 300,                optional fit bounds; lower <= value <= upper
//         "description": "..."}, ...},             optional
//    "datasets": [{"path": "...", "sha256": "<64 hex digits>"}],      optional
//    "fit_configuration": {...}, "fit_quality": {...},                 optional, any JSON
//    "correlation": {"names": [...], "matrix": [[...]]}}               optional; names are
//                                                  parameters of the file, matrix n x n of numbers
//                                                  in [-1, 1] or null (not available)
//
// Parameter names are namespaced "component.parameter" ("valve.natural_frequency"); a name
// without a dot belongs to the model itself. Units are never converted: a parameter file is SI
// only, and whether a unit string matches what the model expects is check_against_table's job.

#include <cstddef>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ident/core/input_error.h"
#include "models/core/parameter_info.h"

namespace hydroid {

/// The format version this build writes and reads ("hydroid_parameter_file").
inline constexpr int kParameterFileVersion = 1;

struct Parameter {
  std::string name;                     ///< as in the model's parameter table
  double value = 0.0;                   ///< SI
  std::string unit;                     ///< SI unit string from the table
  bool free = false;                    ///< true if it was estimated by the fit that wrote the file
  std::optional<double> standard_error; ///< SI, when estimated
  std::optional<double> lower;          ///< fit bound, SI
  std::optional<double> upper;          ///< fit bound, SI
  std::string description;              ///< one line from the parameter table; may be empty
  SourceLocation location;              ///< where its key was in the file read (empty if not read from text)
};

struct DatasetReference {
  std::string path;
  std::string sha256;
};

struct ParameterSet {
  std::string model;                      ///< system or component fitted: "boom", "actuator", "friction", ...
  std::vector<Parameter> parameters;
  std::map<std::string, bool> effects;    ///< effect switches (transport_delay, coulomb_friction, ...)
  std::map<std::string, std::string> structure;  ///< structure option -> choice (opening_interpolation, ...)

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
  /// Sets value and unit of `name`, appending a new (fixed, unbounded) parameter if absent.
  void set(const std::string& name, double value, const std::string& unit);
  bool effect(const std::string& name) const;  ///< false when absent

  std::string source_path;                ///< file it was read from, for messages
};

/// The file's JSON, members in file order (hence ordered_json; it converts to nlohmann::json, but
/// nlohmann::json sorts object keys, so keep ordered_json to keep the parameter order). A
/// non-finite standard_error ("not available") and infinite bounds ("unbounded") are left out; a
/// non-finite value is kept, and rejected by the reader.
nlohmann::ordered_json to_json(const ParameterSet& set);

/// Throws InputError naming `source_path` and the JSON pointer of what is wrong.
ParameterSet parameter_set_from_json(const nlohmann::ordered_json& j, const std::string& source_path);
/// Same; nlohmann::json has already sorted the parameters alphabetically, so that is their order.
ParameterSet parameter_set_from_json(const nlohmann::json& j, const std::string& source_path);

/// Parses and validates the text of a parameter file. Errors name `source_path`:line:column
/// (parse errors and every check on a parsed value), plus duplicate keys nlohmann would accept.
ParameterSet parameter_set_from_text(const std::string& text, const std::string& source_path);

/// Reads `path` (InputError naming it when it cannot be read or is not a valid parameter file) and
/// checks its contents (check_parameter_set, ident/simulation/parameter_file_check.h: SI units only;
/// a registered system's names, units, domains, effects and structure).
ParameterSet read_parameter_set(const std::string& path);

/// Writes `set` as JSON (2-space indent, doubles in shortest round-trip form) through
/// write_file_atomically: refuses to replace an existing file unless `force`. The set is checked
/// as the reader would check it first, so a file that could not be read back is never written.
void write_parameter_set(const ParameterSet& set, const std::string& path, bool force);

/// The text write_parameter_set writes.
std::string parameter_set_text(const ParameterSet& set);

/// A set holding the defaults of a parameter table: every row in table order, value =
/// default_value, unit, bounds [lower, upper] (finite ends only) and description from the row, free = false;
/// hydroid_version and created filled in. A table with a repeated name is a bug (std::logic_error).
ParameterSet make_parameter_set(const std::string& model, const ParameterInfo* rows, std::size_t n);

/// Checks a set read from a file against the model's table and throws one InputError listing every
/// problem, each line naming the file (and line:column where known): a parameter the table does
/// not know (with the nearest known name suggested), a unit string other than the table's, a value
/// outside the table's domain [lower, upper]. Parameters of the table missing from the set are not
/// an error here (ParameterSet::value reports them when they are needed).
void check_against_table(const ParameterSet& set, const ParameterInfo* rows, std::size_t n);

}  // namespace hydroid
