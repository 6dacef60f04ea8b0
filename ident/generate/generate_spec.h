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
//    "sensors": {"y": {"noise": 1e-5, "offset": 0, "quantisation": 1e-6, "sample_rate": 500}},
//                                          optional, per written channel (output or input), sensor.h;
//                                          "sample_rate" > 0 when given (absent: the dataset's)
//    "outputs": ["y", "pA", "pB"],         optional: outputs to write (default: all)
//    "simulation": {"integrator": "rosenbrock", "tolerance": 1e-8, "oversampling": 10, "step": 0}}
//                                          optional: defaults shown ("step": rk4 only, 0 = automatic)
//
// Work: before anything is simulated, generate_dataset counts the integration points (the fine grid,
// or duration / step for RK4 with a smaller "step") and refuses more than `max_points` (default
// kDefaultMaxGeneratePoints; `hydroid generate --max-points N` raises it), so a typo such as
// "step": 1e-12 is an error naming the count, not a run that never ends. Every written value is
// finite: a sensor or input that overflows (noise 1e308) is an error at its key.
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

/// Integration points generate_dataset does without being asked (--max-points): 5e7 is about a
/// minute of RK4 on the boom and 200 MB of trajectory; bundled specs need at most 1e6.
constexpr double kDefaultMaxGeneratePoints = 5e7;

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
  SourceLocation duration_location;  ///< of "duration"
  SourceLocation step_location;      ///< of "simulation"/"step" ("duration" when absent)
  /// Not from the spec: the most integration points generate_dataset accepts (--max-points).
  double max_points = kDefaultMaxGeneratePoints;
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

/// Integration points the spec needs: the fine grid (duration x sample_rate x oversampling), or
/// duration / step for RK4 with a "step" below the fine grid's interval.
double estimated_generate_points(const GenerateSpec& spec);

/// Builds the system, simulates, applies the sensors. InputError for spec/system mismatches (at the
/// spec location), for more than spec.max_points integration points (before any work) and for a
/// non-finite written value (at the sensor or input that made it); RunFailure if the simulation
/// fails (diverges), naming time and state.
GeneratedDataset generate_dataset(const GenerateSpec& spec);

/// Writes DIR/NAME.csv, DIR/NAME.json, DIR/NAME.truth.json atomically; refuses to replace any of
/// them unless `force` (checked for all three before the first is written).
void write_generated_dataset(const GeneratedDataset& dataset, const std::string& directory, bool force);

/// The checks write_generated_dataset makes before writing (folder exists, each file may be written:
/// check_may_write), for a command to make before the simulation starts.
void check_generated_dataset_outputs(const std::string& name, const std::string& directory, bool force);

}  // namespace hydroid
