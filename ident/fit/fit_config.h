#pragma once
// Fit configuration (JSON), read and validated before any work. Format (README "Fitting"):
//
// {
//   "model": "friction_force_balance",                    // see `hydroid fit --list-models`
//   "options": {"variant": "symmetric"},                  // model-specific, optional
//   "experiments": [                                      // one or more, fitted jointly
//     {"path": "../datasets/friction_1.csv",              // relative to this file
//      "columns": {"Vel": "v", "Fcyl": "F"},              // file column -> signal (hydroid::LoadOptions)
//      "units": {"Vel": "mm/s", "Fcyl": "kN"},
//      "hold": {"u_cmd": "zero_order"},                   // zero_order | linear, per file column
//      "derive": [...], "resample": {...}, "decimate": 10, // after the sidecar's (ident/data/derive_spec.h)
//      "mat_variable": "data1",
//      // whole-system fits ("model": "system") only, ident/system_fit/system_fit.h:
//      "mode": "closed_loop",                            // this experiment's operating mode
//      "constant_inputs": {"pS": [200, "bar"]},          // number (SI) or [value, "unit"]
//      "initial_state": "at_rest"}                       // or {"theta": [-40, "deg"], ...}
//   ],
//   "validation": [ {"path": "../datasets/friction_2.csv"} ],   // optional, same shape
//   "start": "start_parameters.json",                     // optional parameter file with start values, or
//   "start": ["nominal.json", "valve.params.json"],
//                                                         // several, later ones win
//   "free": {                                             // estimated parameters
//     "static_force": {"start": 900, "lower": 0, "upper": 5000, "scale": 1000},
//     "coulomb_force": {}                                 // start/bounds/scale default to the table
//   },
//   "fixed": {"moving_mass": 250.0},                       // held at this value (SI)
//   "signals": {"friction_force": {"sigma": 20.0, "weight": 1.0}},   // residual = weight (yh - y) / sigma
//          // whole-system fits also "anti_alias_cutoff": [400, "Hz"] (the sensor's first-order filter)
//   "loss": {"type": "huber", "scale": 3.0},              // squared | huber | cauchy; scale in sigma units
//   "global": {"method": "multistart", "starts": 16, "seed": 1},
//          // or {"method": "nlopt", "algorithm": "GN_CRS2_LM", "max_evaluations": 3000, "local": "ceres"}
//   "solver": {"max_iterations": 200, "function_tolerance": 1e-10},
//   "profile": {"points": 21, "refine_points": 21}        // outer grid of profiled parameters (delay)
// }
//
// Parameters not named in "free" or "fixed" keep their start-file value or the model's table
// default, free or fixed as the table says.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ident/data/experiment.h"
#include "ident/core/json_document.h"
#include "ident/fit/signal_spec.h"
#include "ident/params/parameter_set.h"

namespace hydroid::fit {

struct ExperimentSpec {
  std::string path;        ///< resolved (relative to the configuration file)
  std::string given_path;  ///< as written in the configuration
  LoadOptions options;
  ExperimentConditions conditions;  ///< "mode", "constant_inputs", "initial_state" (system fits)
  std::string pointer;     ///< JSON pointer of the entry, for errors
};

struct ParameterSpec {
  std::string name;
  bool free = false;
  std::optional<double> start;  ///< free: start value; fixed: the value
  std::optional<double> lower;
  std::optional<double> upper;
  std::optional<double> scale;
  std::string pointer;
};

enum class LossKind { kSquared, kHuber, kCauchy };

struct LossSpec {
  LossKind kind = LossKind::kSquared;
  double scale = 1.0;  ///< in units of the normalised residual (sigmas), > 0
};

enum class GlobalMethod { kNone, kMultistart, kNlopt };

struct GlobalSpec {
  GlobalMethod method = GlobalMethod::kNone;
  int starts = 8;                  ///< multistart: number of Latin-hypercube starts (plus the given start)
  unsigned seed = 1;               ///< multistart: RNG seed
  std::string algorithm = "GN_CRS2_LM";  ///< nlopt: GN_CRS2_LM, GN_DIRECT_L or G_MLSL_LDS
  std::string local = "ceres";     ///< nlopt: polish with "ceres" only, or "LN_BOBYQA" then Ceres
  int max_evaluations = 3000;      ///< nlopt: cost evaluations of the global stage
  int start_iterations = 30;       ///< multistart: Ceres iterations per start before the final polish
};

struct SolverSpec {
  int max_iterations = 200;
  double function_tolerance = 1e-10;
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-10;
};

struct ProfileSpec {
  int points = 21;         ///< coarse grid over the bounds
  int refine_points = 21;  ///< fine grid over +-1 coarse step around the best
};

/// One start parameter file. Fits write "component.field" names, as the systems declare them, so a
/// component fit's file starts a system's parameters as it is. `prefix` and `strip_prefix` are
/// deprecated (they renamed the old table names, "valve_delay" -> "valve.delay", which are now
/// translated when read, ident/params/legacy_names.h): they apply only to names without a '.', and
/// a note says so.
struct StartFile {
  std::string path;          ///< resolved against the configuration's folder
  std::string prefix;        ///< "" = names as in the file
  std::string strip_prefix;  ///< removed first; "" = none
  std::string pointer; ///< JSON pointer of the entry, for messages
};

struct FitConfig {
  std::string path;  ///< configuration file
  nlohmann::json json;
  JsonDocument locator;  ///< where each value of the text is (ident/core/json_document.h), for messages
  std::string model;
  nlohmann::json options = nlohmann::json::object();
  std::vector<ExperimentSpec> experiments;
  std::vector<ExperimentSpec> validation;
  /// Start parameter files in order (later ones override earlier ones); empty = none.
  std::vector<StartFile> start_files;
  std::vector<ParameterSpec> parameters;  ///< "free" entries, then "fixed" entries
  std::vector<SignalSpec> signals;
  LossSpec loss;
  GlobalSpec global;
  SolverSpec solver;
  ProfileSpec profile;
};

/// Parses and checks the shape of a configuration (keys, types, values, bounds against explicit
/// starts). Model-, parameter- and data-dependent checks happen in prepare_fit (fit_engine.h).
/// Throws InputError naming `path`, line:column and the JSON pointer.
FitConfig parse_fit_config(const std::string& text, const std::string& path);
FitConfig read_fit_config(const std::string& path);

/// load_experiment for an entry of "experiments" / "validation": an error about the file as a whole
/// (a directory, not a .csv or .mat, unreadable) also names the configuration key that gave the path.
Experiment load_configured_experiment(const ExperimentSpec& spec, const JsonDocument& locator);

/// Rethrows `error` (about a file a configuration names) with " (WHAT, named by \"POINTER\" at
/// config.json:L:C)" appended, keeping its own location.
[[noreturn]] void rethrow_naming_key(const InputError& error, const JsonDocument& locator,
                                     const std::string& pointer, const std::string& what);

/// One start file, old names translated (legacy_names.h), then names without a '.' renamed
/// (strip_prefix, then prefix); each translation or use of the deprecated keys appends a note to
/// `notes` (if given). Throws InputError at the configuration entry when the file is missing, and
/// the parameter-file reader's errors.
ParameterSet read_start_file(const StartFile& file, const JsonDocument& locator, std::vector<std::string>* notes = nullptr);

/// The start values: every start file read (in order, later values win), names prefixed; the
/// result's model is the first file's. nullopt when the configuration names none. Throws
/// InputError for an unreadable file, naming the configuration entry.
std::optional<ParameterSet> read_start_parameters(const FitConfig& config, std::vector<std::string>* notes = nullptr);

/// A quantity of a configuration: a number (SI) or [value, "unit"] converted by the unit table
/// (ident/data/units.h). InputError at `pointer` otherwise.
SiQuantity read_quantity(const nlohmann::json& j, const JsonDocument& locator, const std::string& pointer);

/// Configuration -> JSON as stored in the parameter file's "fit_configuration".
nlohmann::json to_json(const FitConfig& config);

}  // namespace hydroid::fit
