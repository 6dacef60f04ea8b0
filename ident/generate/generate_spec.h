#pragma once
// `hydroid generate SPEC.json -o DIR`: a synthetic experiment from a registered system, known
// parameters, designed inputs and a sensor model, with the truth stored apart.
//
// SPEC (JSON; unknown keys are errors, every error names SPEC:line:column and the JSON pointer):
//   {"name": "boom_chirp",                 required: output stem, DIR/NAME.csv, .json, .truth.json
//    "description": "...",                 optional
//    "system": "boom",                     required unless "parameters" is a file (then its model)
//    "mode": "open_loop",                  optional, the system's default mode otherwise
//    "opening_interpolation": "linear",    optional: a structure option of the system (its
//                                          declaration's "structure"; the boom's: monotone_cubic
//                                          (default) or linear); over a parameter file's "structure"
//    "parameters": "boom_truth.json"       a parameter file (relative to SPEC's folder) ...
//              | {"valve.natural_frequency": 40.0, ...},   ... or SI values over the table defaults
//    "effects": {"coulomb_friction": true},    optional; replaces a parameter file's effects
//    "duration": 10.0, "sample_rate": 1000.0,  required [s], [Hz]; samples at k / sample_rate
//    "seed": 42,                           required, integer in [0, 2^64)
//    "inputs": {"u": {"type": "chirp", ...}, "pS": {"type": "constant", "value": 2e7}},
//                                          required: one signal per input the mode reads (signals.h)
//    "hold": {"u": "zero_order", "pS": "linear"},
//                                          optional, per input: held over each sample period as a
//                                          digital controller writes it, or linear; default
//                                          models/system/input_hold.h (u, theta_ref held)
//    "sensors": {"y": {"noise": 1e-5, "offset": 0, "quantisation": 1e-6, "sample_rate": 0}},
//                                          optional, per written channel (output or input), sensor.h
//    "outputs": ["y", "pA", "pB"],         optional: outputs to write (default: all)
//    "simulation": {"integrator": "rosenbrock", "tolerance": 1e-8, "oversampling": 10, "step": 0}}
//                                          optional: defaults shown ("step": rk4 only, 0 = automatic)
//
// Not an inverse crime: the inputs are evaluated and the system is integrated on a grid
// `oversampling` times finer than the samples, with the adaptive Rosenbrock reference (tolerance on
// state/scale), while fits use fixed-step RK4 on the sampled inputs; sensor noise, offsets and
// quantisation are added after.
//
// Writes DIR/NAME.csv (t, the mode's inputs, the chosen outputs; SI), DIR/NAME.json (sidecar:
// description, rig "simulated", reference, units, per-channel effective noise) and
// DIR/NAME.truth.json: a parameter file of the parameters and effects used (every parameter of
// the system, SI), its "fit_configuration" holding {"generated_by": spec, seed, integrator, ...}
// and "datasets" the CSV's SHA-256. No fitting code reads the truth; tests and humans compare
// against it. The same spec and seed give byte-identical files (no timestamps in them).

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "ident/data/experiment.h"
#include "ident/generate/sensor.h"
#include "ident/generate/signals.h"
#include "ident/params/parameter_set.h"
#include "ident/simulation/system_registry.h"

namespace hydroid {

struct GenerateSpec {
  std::string path;                ///< the spec file as given ("" if parsed from text without a file)
  std::string name;
  std::string description;
  std::string system;
  std::string mode;                ///< "" = default
  SourceLocation system_location;  ///< of "system" (or of "parameters" when the file names it)
  SourceLocation mode_location;
  StructureChoices structure;      ///< structure option keys of the spec (over the parameter file's)
  std::map<std::string, SourceLocation> structure_locations;
  ParameterSet parameters;         ///< from the file or inline (inline: model = system, locations in the spec)
  std::string parameter_file;      ///< path as resolved, "" if inline
  bool effects_given = false;      ///< spec "effects" present (replaces the parameter file's)
  std::map<std::string, bool> effects;
  SourceLocation effects_location;
  double duration = 0.0;
  double sample_rate = 0.0;
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, SignalSpec>> inputs;  ///< in spec order
  std::map<std::string, SourceLocation> input_locations;
  std::map<std::string, InputHold> holds;  ///< input -> hold from "hold"; others: standard_input_hold
  std::vector<std::pair<std::string, SensorSpec>> sensors;
  std::map<std::string, SourceLocation> sensor_locations;
  std::vector<std::string> outputs;  ///< empty = all
  SourceLocation outputs_location;
  Integrator integrator = Integrator::rosenbrock;
  double tolerance = 1e-8;
  std::size_t oversampling = 10;
  double step = 0.0;
  nlohmann::ordered_json json;     ///< the spec as read, for the truth file
  SourceLocation root;             ///< the spec file (line 0) for file-level messages

  /// The hold input `name` is generated with: the spec's "hold", else standard_input_hold(name).
  InputHold hold_of(const std::string& name) const {
    const auto it = holds.find(name);
    return it != holds.end() ? it->second : standard_input_hold(name);
  }
};

/// Parses and checks the spec's shape and values (not yet against a system). InputError at
/// path:line:column naming the JSON pointer, what was expected and what was found.
GenerateSpec parse_generate_spec(const std::string& text, const std::string& path);
GenerateSpec read_generate_spec(const std::string& path);

struct GeneratedDataset {
  std::string name;
  Experiment experiment;       ///< what the CSV holds (measured channels, SI)
  std::string csv_text;
  std::string sidecar_text;
  std::string truth_text;
  SimulationReport report;
};

/// Builds the system, simulates, applies the sensors. InputError for spec/system mismatches (at the
/// spec location); RunFailure if the simulation fails (diverges), naming time and state.
GeneratedDataset generate_dataset(const GenerateSpec& spec);

/// Writes DIR/NAME.csv, DIR/NAME.json, DIR/NAME.truth.json atomically; refuses to replace any of
/// them unless `force` (checked for all three before the first is written).
void write_generated_dataset(const GeneratedDataset& dataset, const std::string& directory, bool force);

}  // namespace hydroid
