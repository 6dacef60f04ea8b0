#pragma once
// An experiment: one recorded (or generated) run, every signal in SI units on a common time base.
// The data contract (README "Data contract", docs/data.md) is enforced by the loaders; this
// struct is what every fit, simulation and diagnosis reads. Signals are addressed by name, never by
// column index.
//
// Sources:
//  - CSV: optional leading '#' lines, one header row, comma-separated numbers; first column `t` [s],
//    strictly increasing. Optional sidecar NAME.json beside NAME.csv:
//      {"description": "...", "rig": "...", "reference": "...", "notes": "...",
//       "units":   {"p_chamber_1": "bar", "y": "mm"},      // keys are FILE columns
//       "columns": {"p_chamber_1": "pA"},                  // file column -> signal name
//       "noise":   {"p_chamber_1": 0.05},                  // sensor noise std, in the column's file unit
//       "hold":    {"u_cmd": "zero_order"},                // zero_order | linear (default: standard_input_hold)
//       "resample": {...}, "derive": [...], "decimate": N} // derived signals (ident/data/derive_spec.h)
//  - MATLAB .mat (v5, v7, v7.3 via libmatio): a struct variable whose fields are equal-length numeric
//    vectors (e.g. data1.SpoolPOS, data1.QA), or plain top-level vector variables; time field `t`
//    or `time`. The same sidecar NAME.json applies.
// Units are converted to SI by the one table in ident/data/units.h.

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ident/data/derive_spec.h"
#include "ident/data/experiment_conditions.h"
#include "models/system/input_hold.h"

namespace hydroid {

struct Signal {
  std::string name;           ///< standard name after mapping (u, x, pS, pT, pA, pB, y, v, a, F, qA, qB, theta, theta_ref) or the file's own
  std::string source_column;  ///< column (or .mat field) it was read from
  std::string file_unit;      ///< unit in the file before conversion ("" = none given: SI already, or unknown for non-standard names)
  std::vector<double> values; ///< SI, one per time sample
  std::string si_unit;        ///< SI unit of `values` ("1" dimensionless; "" unknown: a non-standard column without a unit)
  double noise_std = 0.0;     ///< noise standard deviation in SI (sidecar "noise", propagated through derive/decimate); 0 = not stated
  InputHold hold = InputHold::linear;  ///< between samples; load_experiment sets it for every loaded signal
  std::string hold_source{};  ///< "sidecar", "configuration", "default for u", "derived from y"; "" = built in code
  std::string derivation{};   ///< how a derived signal was made (ident/data/derive.h); "" = recorded
};

/// One step of the "resample" / "derive" / "decimate" processing, as inspect prints it.
struct ProcessingStep {
  std::string description;        ///< e.g. "decimated by 10: ..."
  std::size_t dropped_start = 0;  ///< samples removed at the start (at the rate before the step)
  std::size_t dropped_end = 0;    ///< samples removed at the end
};

struct Experiment {
  std::string path;           ///< file as given by the user
  std::string description;    ///< from the sidecar, may be empty
  std::string rig;            ///< from the sidecar, may be empty
  std::string sha256;         ///< content hash of the data file, for provenance
  std::vector<double> time;   ///< t [s], strictly increasing
  std::vector<Signal> signals;

  bool uniform_sampling = false;  ///< all steps within 1e-6 relative of the mean step
  double sample_period = 0.0;     ///< mean step [s] (also when not uniform)

  std::string sidecar_path;   ///< the NAME.json that was applied, "" if none
  std::string time_column;    ///< column (or .mat field) the time was read from
  std::string time_unit;      ///< unit of that column in the file ("" = s)
  int header_line = 0;        ///< CSV: 1-based line of the header row; .mat: 0
  double largest_step = 0.0;  ///< largest time step of the file as read [s]
  std::size_t largest_step_row = 0;      ///< the sample (0-based) after it
  SourceLocation largest_step_location;  ///< that sample's time cell (CSV: line and column 1)
  std::vector<ProcessingStep> processing;  ///< resample / derive / decimate, in the order applied
  /// Mode, constant inputs and initial state the configuration's entry states (whole-system fits;
  /// empty = the fit's options and the consistent initial state).
  ExperimentConditions conditions;

  std::size_t size() const { return time.size(); }
  /// The first `samples` samples (all if fewer): every signal cut alike, provenance kept.
  Experiment leading(std::size_t samples) const;
  const Signal* find(const std::string& name) const;
  /// The hold of the named signal as an input (linear for a signal the experiment lacks).
  InputHold hold_of(const std::string& name) const;
  /// The named signal as a model reads it in its standard role (README "Data contract": `y` a
  /// position in m, `pA` a pressure in Pa, ...): nullptr when absent; throws InputError naming this
  /// file, the column, its unit and `needed_by` when the signal's unit is not the role's. Columns
  /// that are not standard names, or carry no unit, bind as they are. `role_unit` (SI) replaces
  /// the standard name's unit where the reader declares its own (a system's input or output port).
  const Signal* bind(const std::string& name, const std::string& needed_by, const std::string& role_unit = "") const;
  /// bind(), and an InputError naming this file, the signal, and `needed_by` when it is absent.
  const std::vector<double>& require(const std::string& name, const std::string& needed_by,
                                     const std::string& role_unit = "") const;
  /// Any signal in whatever unit it carries (an FRF's input and output); absent is an InputError.
  const std::vector<double>& require_any_unit(const std::string& name, const std::string& needed_by) const;
  /// Throws InputError naming this file if sampling is not uniform and `method` needs it.
  void require_uniform_sampling(const std::string& method) const;
  /// Throws InputError at the sample after the gap when one time step is more than
  /// kMaxTimeGapInMedianSteps median steps: `method` (a simulation-error fit) would integrate
  /// through it, minutes of work for nothing the data can show.
  void require_no_time_gaps(const std::string& method) const;
};

/// A step of more than this many median steps is a gap in the record, not jitter or a dropped
/// sample (a 1 kHz record's 0.1 s pause); simulation-based fits refuse it.
constexpr double kMaxTimeGapInMedianSteps = 100.0;

struct LoadOptions {
  /// file column (or .mat field) -> signal name; overrides the sidecar's "columns".
  std::map<std::string, std::string> column_map;
  /// file column -> unit; overrides the sidecar's "units".
  std::map<std::string, std::string> units;
  /// file column -> "zero_order" | "linear"; overrides the sidecar's "hold".
  std::map<std::string, std::string> hold;
  /// A configuration's "resample" / "derive" / "decimate", applied after the sidecar's.
  SignalProcessing processing;
  /// .mat only: the struct variable to read (e.g. "data1"); empty = top-level variables or the only struct.
  std::string mat_variable;

  /// Where the entries of column_map / units / hold were written when a configuration gave them, so
  /// that messages point at its key, not at a command-line flag and the data file. Absent: the
  /// command line's --map / --unit / --hold.
  struct GivenAt {
    std::string what;                            ///< e.g. "fit configuration \"columns\""
    std::map<std::string, SourceLocation> keys;  ///< file column -> location of its key
  };
  std::optional<GivenAt> column_map_at, units_at, hold_at;
};

/// Loads a .csv (with optional NAME.json sidecar) or a .mat file. Throws InputError with file,
/// line and column for every violation of the data contract.
Experiment load_experiment(const std::string& path, const LoadOptions& options = {});

/// Parses "COLUMN=VALUE" (a --map or --unit argument) into `into`; throws InputError naming `flag`
/// and the text if there is no '=' or either side is empty.
void parse_assignment(const std::string& flag, const std::string& text,
                      std::map<std::string, std::string>& into);

}  // namespace hydroid
