#pragma once
// `hydroid fit` with "model": "frequency": one stage of the paper's frequency-domain identification
// (Plummer 2008, Sec. 4 and Appendix) run from a fit configuration, on time data (the FRF is
// estimated, ident/frequency/frf.h) or on an FRF file (ident/frequency/frf_io.h).
//
//   {"model": "frequency",
//    "options": {"stage": "valve",                 // valve (x/u) | mechanical (a/y) | hydraulic (y/u)
//                "input": "u", "output": "x",      // signals of the FRF output/input
//                "reference": "u",                 // optional: H = P_ref,out / P_ref,in (time data)
//                "segment": 2048, "overlap": 0.5, "window": "hann",      // Welch (time data)
//                "periodic": 0, "skip_periods": 1,                        // periodic mode (time data)
//                "band": [2, 400], "minimum_coherence": 0.9,              // lines fitted [Hz]
//                "max_delay": 0.02, "max_iterations": 200,
//                "dc_gain": "fixed",                // valve: "free" fits the static gain K of x/u
//                "valve_parameters": "frf_valve.params.json",     // hydraulic: V(s) from a valve fit
//                "mechanics_parameters": "frf_mech.params.json"}, // hydraulic: F(s) from a mechanical fit
//    "experiments": ["../datasets/table_valve_chirp.csv"],            // exactly one
//    "fixed": {"table.mass": 11500},               // known values (SI), table names of actuator_appendix.h
//    "start": "known.params.json"}                 // optional: known values not in "fixed"
//
// Known values are looked up in "fixed", then valve_parameters, mechanics_parameters and the
// "start" file, in that order. Stages and what they need:
//   valve       V(s) eq. (17): wnv, zeta_v, D (and K with "dc_gain": "free"), or the reduced lag
//               the data support (valve_model_selection.h: first order + delay, real-pole pair),
//               chosen by BIC, with a warning for each parameter the band does not constrain.
//               Nothing known.
//   mechanical  (A13)-(A15): Km, Cm, Kp, Cp from ÿa/yc. Known: table.mass.
//   hydraulic   (A32)-(A38): Kv, B, Cb from yc/u. Known: valve.natural_frequency, valve.damping_ratio,
//               valve.delay, table.mass, mount.stiffness, mount.damping, pushrod.stiffness,
//               pushrod.damping, cylinder.piston_area, cylinder.half_volume,
//               cylinder.leakage_coefficient, cylinder.nominal_pressure, supply.pressure, supply.return_pressure.
//
// An experiment is an FRF file when its first line that is not a '#' comment starts with a
// frequency column (f_Hz, f, freq, frequency; case-insensitive); otherwise it is time data (contract
// CSV with sidecar, or .mat) and the FRF is estimated from "input" and "output".
//
// Configuration errors throw InputError naming the configuration's file:line:column (JsonDocument);
// numerical failures of a fit are returned statuses (ok == false with a reason).

#include <complex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ident/data/experiment.h"
#include "ident/fit/fit_config.h"
#include "ident/frequency/frf.h"
#include "ident/frequency/frf_fit.h"
#include "ident/frequency/valve_model_selection.h"
#include "ident/params/parameter_set.h"

namespace hydroid::frequency {

enum class Stage { kValve, kMechanical, kHydraulic };

/// "valve", "mechanical", "hydraulic".
const char* stage_name(Stage stage);
/// The transfer function a stage fits and where the paper gives it, e.g. "valve spool V(s) = x/u, eq. (17)".
std::string what_is_fitted(Stage stage);

/// Everything a frequency fit reads, checked against the configuration.
struct FrequencyFitSetup {
  Stage stage = Stage::kValve;
  std::string input, output, reference;  ///< signal names (reference may be empty)
  FrfOptions frf;                        ///< estimation from time data
  FitOptions fit;                        ///< band, coherence, solver

  std::string experiment_path;   ///< resolved path of the one experiment
  bool experiment_is_frf = false;
  std::vector<std::string> notes;  ///< decisions taken while reading (old parameter names translated)
  Experiment time_data;          ///< loaded when !experiment_is_frf
  Frf measured;                  ///< read or estimated
  FrfEstimate estimate;          ///< how `measured` was estimated (time data only)
  std::string sha256;            ///< of the experiment file
  std::string input_unit, output_unit;  ///< SI units of the signals ("" = unknown, e.g. FRF files)

  /// Known values (SI) by table name (valve.natural_frequency, table.mass, cylinder.piston_area, ...).
  linear::ValveDynamicsParams<double> valve{0.0, 0.0, 0.0};
  linear::MechanicalParams<double> mechanics{0.0, 0.0, 0.0, 0.0, 0.0};
  linear::HydraulicParams<double> hydraulic{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  std::vector<std::string> parameter_files;  ///< files known values came from (provenance)
  /// Hydraulic stage: covariance of the known wnv, zeta_v, D, Km, Cm, Kp, Cp [SI] from the
  /// standard errors (and correlations) of the parameter files they came from; values given in
  /// "fixed" are exact. Propagated into the refined standard errors (frf_fit.h fit_hydraulic).
  UpstreamCovariance upstream_covariance = UpstreamCovariance::Zero();

  std::string config_path;
  nlohmann::json configuration;  ///< stored in the parameter file
};

/// Parses options, loads the experiment, estimates or reads the FRF and the known values.
/// Throws InputError (file:line:column of the configuration) for anything the user must fix.
FrequencyFitSetup setup_frequency_fit(const fit::FitConfig& config);

/// One row of the summary and the parameter file.
struct FrequencyParameter {
  std::string name;         ///< table name (actuator_appendix.h)
  std::string unit;
  double linear = 0.0;      ///< linear least-squares (valve: delay scan + LS) answer
  double refined = 0.0;     ///< Ceres refinement
  double sigma = 0.0;       ///< 1σ of `refined` (0 = not available)
  bool free = true;         ///< false: known value or derived from the free ones
  std::string description;
};

struct FrequencyFitOutcome {
  bool ok = false;
  std::string reason;
  Stage stage = Stage::kValve;
  std::vector<FrequencyParameter> parameters;  ///< fitted first, then derived, then known
  double linear_cost = 0.0, refined_cost = 0.0;
  ResponseError linear_error, refined_error;
  std::size_t lines = 0;
  /// Every measured line inside the band (also those below the coherence threshold) and the
  /// refined model on them (for the Bode plot).
  std::vector<double> frequency;
  std::vector<std::complex<double>> measured, model;
  std::vector<double> coherence;
  nlohmann::json stage_details;  ///< linear coefficients (a, b, c / g, d, e) with 1σ; valve: model choice
  /// Parameters the data do not constrain, and why (valve stage: valve_model_selection.h).
  std::vector<std::string> warnings;
  /// Correlation of the refined free parameters, {"names": [...], "matrix": [[...]]} (null when
  /// the covariance is not available): a chained stage reads it with the standard errors.
  nlohmann::json correlation;
  /// Valve stage: every candidate model, the one chosen (whose parameters are `parameters`) and why.
  std::optional<ValveSelection> valve_selection;
};

/// A stage's setup with its outcome: the "frequency" fit kind's outcome (ident/fit_kinds/frequency.cc).
struct FrequencyFitRun {
  FrequencyFitSetup setup;
  FrequencyFitOutcome outcome;
};

/// Runs the stage's fit (fit_valve, fit_mechanical or fit_hydraulic) on the setup's FRF.
FrequencyFitOutcome run_frequency_fit(const FrequencyFitSetup& setup);

/// Parameter file: model "frequency_<stage>", fitted parameters free with standard_error, known
/// ones fixed, datasets with sha256, the configuration, and fit_quality with the linear and the
/// refined answer and their ResponseError.
ParameterSet to_parameter_set(const FrequencyFitSetup& setup, const FrequencyFitOutcome& outcome);

/// Table parameter / linear LS / refined / 1σ / unit, then magnitude and phase errors of both.
std::string format_frequency_fit_summary(const FrequencyFitSetup& setup, const FrequencyFitOutcome& outcome);

}  // namespace hydroid::frequency
