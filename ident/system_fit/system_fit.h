#pragma once
// Whole-system fits by simulation error (output error): any system of the framework
// (models/system/system.h) -- boom, actuator or a test's toy -- with a chosen subset of its declared
// parameters free, fitted to one or more experiments jointly and checked on others.
//
//   measured inputs (u or theta_ref, pS, pT, load ...) --> InputSource --> RK4<Jet> --> outputs y_hat
//   residual r_k,j = w_j (y_hat_j(t_k) + offset_j - y_j(t_k)) / sigma_j     (dimensionless)
//
// Methods (SystemFitOptions::method; the automatic choice and its reason are reported):
//   single shooting    one residual block per experiment: the whole record simulated from the
//                      system's consistent initial state (initial_state()), dynamic residual count
//                      samples x signals. Jacobian by forward-mode Jets through the fixed-step RK4:
//                      ONE simulation with ceres::Jet<double, N>, N = number of free parameters
//                      (rounded up to an instantiated width 2, 4, 6, 8, 12, 16, 24, 32; more columns
//                      take ceil(columns/32) passes) -- never 2n+1 finite-difference runs.
//   multiple shooting  the record split into segments; the initial state of every segment but
//                      the first is an extra parameter block (in units of the declared state scales),
//                      continuity residuals (x_end(segment j) - s_{j+1}) / (scale * continuity_tolerance)
//                      join them; the first segment starts at the consistent initial state. Sparse
//                      normal Cholesky (SuiteSparse / Eigen sparse) when Ceres has it, else DENSE_SCHUR.
//                      Segment starts come from the simulation at the start parameters, overwritten
//                      by measured outputs that are states (same name, e.g. pA, pB, x).
//   automatic          multiple shooting when the record is longer than auto_time_constants time
//                      constants 1/|Re lambda| of the slowest lightly-damped mode (damping ratio <
//                      lightly_damped_ratio) of the state Jacobian at the start, when a mode grows
//                      by more than e over the record, or when the start simulation diverges;
//                      single shooting otherwise.
//
// Integrator step: RK4 with the default-step rule of ident/simulation/step_choice.h (|lambda| h <=
// stability_limit) applied at the WORST case over the corners of the free parameters' bounds (all
// 2^n corners for n <= 10, else the 2n one-at-a-time extremes plus random corners) and at states
// along the start simulation, so every parameter the solver may visit integrates stably.
//
// Robustness: a simulation that diverges (the integrator's guard) gives finite residuals: the samples
// before the failure as computed, every later one divergence_residual (a large constant), so the cost
// rises and Ceres rejects the step; with reject_divergence the cost function returns false instead.
//
// Output goes through the fit engine's types (ident/fit/fit_engine.h): a FitJob (with a FitModel
// adapter of the system, SystemFitModel in system_fitter.h) and a FitResult, so the parameter file,
// the summary with standard errors and correlation, and the quality tables per experiment and signal
// are exactly those of `hydroid fit`.
//
// Configuration (a `hydroid fit` configuration with "model": "system"; parsed by the fit engine's
// parse_fit_config, model options below):
//   {"model": "system",
//    "options": {"system": "actuator", "mode": "open_loop", "effects": ["transport_delay"],
//                "method": "auto", "segment_duration": 0.5, "continuity_tolerance": 1e-4,
//                "step": 0, "inputs": {"pS": 2.1e7}, "offsets": ["pA", "pB"]},
//    "experiments": [...], "validation": [...],
//    "free": {"valve.natural_frequency": {"start": 300}, ...}, "fixed": {...},
//    "signals": {"y": {"sigma": 1e-5}, "pA": {"sigma": 2e4}}, "solver": {"max_iterations": 50}}
//
// Structure options: every option the system declares (SystemDeclaration::structure) is a model
// option of the same name, e.g. for the boom
//   "options": {"system": "boom", "opening_interpolation": "linear"}
// ("monotone_cubic", the default: pchip between the valve's opening-table points; "linear": straight
// lines as a Simulink 1-D lookup table, regularised within 1 % of the shorter neighbouring interval
// around each knot, models/valve/opening_table.h). The parameter file the fit writes records every
// declared option's choice in "structure", so `hydroid simulate` / `export` rebuild the same model.
//
// Per experiment (an "experiments" / "validation" entry, beside "path", "columns", "hold"):
//   {"path": "staircase.csv", "mode": "closed_loop"},
//   {"path": "pulse.csv", "mode": "open_loop", "constant_inputs": {"pS": [180, "bar"], "pT": 2e5},
//    "initial_state": {"theta": [-40, "deg"]}}
//   "mode"             the system's mode for this record; default: the "mode" option, else the
//                      system's default mode. Each experiment is simulated by a system instance of
//                      its mode (SystemFitModel holds one per mode), in single and multiple shooting;
//   "constant_inputs"  input -> number (SI) or [value, "unit"], held over the record; over a recorded
//                      column of that input and over the "inputs" option (which fills only inputs the
//                      record lacks). The input must be one the experiment's mode reads;
//   "initial_state"    "at_rest" (default: the system's consistent initial state at the first sample)
//                      or state -> number (SI) or [value, "unit"], replacing those states of the
//                      consistent initial state (declared state names, e.g. the boom's x, valve.v, pA,
//                      pB, theta, omega, delay.z1, delay.z2); the stated values carry no parameter
//                      derivative.
// Unknown modes, inputs and states and units of the wrong dimension are InputErrors at the entry's
// key (file:line:column and JSON pointer), with the nearest declared name suggested.
//
// Sensor dynamics: a fitted signal read through a first-order anti-alias filter states its corner,
//   "signals": {"pA": {"sigma": 5e3, "anti_alias_cutoff": [400, "Hz"]}}
// (number in Hz or [value, "unit"] of a frequency); the system's prediction of that signal passes
// through the same filter before it is compared, in fits, validation and diagnosis
// (models/sensor/anti_alias_filter.h). Without it, a filter's lag tau = 1/(2 pi f_c) on fast
// pressures looks like a model error: 0.4 ms at 400 Hz imitates a transport delay (docs/diagnose.md).

#include <complex>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ident/data/experiment.h"
#include "ident/fit/fit_config.h"
#include "ident/fit/fit_engine.h"
#include "ident/params/parameter_set.h"
#include "models/system/declaration.h"
#include "models/sensor/anti_alias_filter.h"
#include "models/system/input_source.h"
#include "models/system/trajectory.h"

namespace hydroid::system_fit {

enum class Method { kAutomatic, kSingleShooting, kMultipleShooting };

/// "auto", "single_shooting", "multiple_shooting".
const char* method_name(Method method);

struct SystemFitOptions {
  std::string system;   ///< registered name ("boom", "actuator") or a test's toy name
  std::string mode;     ///< "" = the system's default mode ("open_loop"; "closed_loop": theta_ref is the input);
                        ///< an experiment's "mode" overrides it for that experiment
  EffectSet effects;    ///< effects switched on
  /// Structure options (declaration().structure) -> choice, e.g. {"opening_interpolation": "linear"};
  /// an option not named takes its default.
  StructureChoices structure;
  /// Declared inputs the experiments do not record, held constant [SI] (e.g. a regulated pS); an
  /// experiment's "constant_inputs" override them for that experiment.
  std::map<std::string, double> constant_inputs;
  /// Signals that get a free sensor offset parameter "offset.<signal>" (start 0, bounds +-offset_bound x sigma).
  std::vector<std::string> offsets;
  double offset_bound_sigmas = 1e3;  ///< offset bounds in units of the signal's sigma

  Method method = Method::kAutomatic;
  double segment_duration = 0.0;        ///< [s] multiple shooting; 0 = automatic (see choose_method)
  double continuity_tolerance = 1e-4;   ///< [-] a defect of tol x state scale weighs like one sigma
  bool measured_initial_states = true;  ///< multiple shooting: start segments at measured states
  double step = 0.0;                    ///< [s] largest RK4 step; 0 = the worst-case rule above
  /// The step rule's corners: 0 = the free parameters' bounds; b > 0 = a box around the start,
  /// start -+ b max(|start|, 1e-2 (upper - lower)) within the bounds, for a refit that starts near
  /// its optimum (a diagnosis polish): a far bound corner can force several times the steps the
  /// fit ever needs (a friction force at 10x the nominal value: 6 RK4 steps per sample instead
  /// of 1). Leaving the box is caught by the divergence guard (the trust region steps back).
  double step_box = 0.0;
  double stability_limit = 2.0;         ///< |lambda| h of the step rule, (0, 2.6]
  int max_corner_checks = 1024;         ///< parameter-bound corners examined by the step rule
  double divergence_factor = 1e6;       ///< simulation guard: |x_i| > factor x scale_i
  double divergence_residual = 1e3;     ///< [sigma] residual of every sample after a divergence
  bool reject_divergence = false;       ///< a diverging simulation returns false (step rejected)
  double auto_time_constants = 50.0;    ///< automatic method threshold (record / slowest time constant)
  double lightly_damped_ratio = 0.3;    ///< modes with damping ratio below this are lightly damped

  std::string Validate() const;
};

/// Everything a system fit reads. The parameter, signal, loss and solver specs are the fit
/// engine's own (fit_config.h).
struct SystemFitSetup {
  SystemFitOptions options;
  std::vector<fit::ParameterSpec> parameters;  ///< "free" and "fixed" entries (declared names)
  std::vector<fit::SignalSpec> signals;        ///< outputs to match; empty = every declared output recorded
  fit::LossSpec loss;
  fit::SolverSpec solver;
  std::vector<Experiment> estimation;
  std::vector<Experiment> validation;
  std::optional<ParameterSet> start;  ///< start values (a previous fit or a nominal set)
  std::string config_path;            ///< for messages and provenance
  JsonDocument locator;           ///< locates configuration errors ("" file = programmatic setup)
  nlohmann::json configuration;       ///< stored in the parameter file
  std::vector<std::string> notes;     ///< decisions taken while reading (old parameter names translated)
};

/// What the fit did beyond the engine's FitResult: method and why, step and why, costs.
struct SystemFitReport {
  Method method = Method::kSingleShooting;
  std::string method_reason;
  double record_duration = 0.0;          ///< [s] longest estimation record
  double slowest_time_constant = 0.0;    ///< [s] of the slowest lightly-damped mode (0 = none)
  double step = 0.0;                     ///< [s] RK4 step used (per sample interval of the first estimation record)
  int substeps = 1;                      ///< RK4 steps per sample interval
  std::complex<double> fastest_eigenvalue;  ///< [1/s] the worst case found by the step rule
  std::string step_reason;
  int segments = 0;                      ///< multiple shooting segments over all experiments
  double segment_duration = 0.0;         ///< [s]
  std::string linear_solver;
  double max_continuity_defect = 0.0;    ///< [state scales] multiple shooting, at the estimate
  int jet_width = 0;                     ///< N of ceres::Jet<double, N>
  int jacobian_passes = 1;               ///< Jet simulations per Jacobian evaluation of a block
  long double_simulations = 0;           ///< residual-only block evaluations
  long jet_simulations = 0;              ///< Jacobian block evaluations (each = jacobian_passes Jet runs)
  double double_seconds = 0.0;
  double jet_seconds = 0.0;
  double jacobian_cost_ratio = 0.0;      ///< time of one Jacobian evaluation / one double simulation
  double bytes_per_sample = 0.0;         ///< trajectory memory of one Jet simulation per sample
  int iterations = 0;
  double wall_seconds = 0.0;             ///< whole fit including covariance and quality
  std::vector<std::string> notes;
};

struct SystemFitOutcome {
  fit::FitJob job;        ///< model adapter, experiments, parameters (declared + offsets), signals
  fit::FitResult result;  ///< estimate, standard errors, covariance, correlation, quality rows
  SystemFitReport report;
};

/// One registered system type's fit entry (system_fitter.h: HYDROID_REGISTER_FITTED_SYSTEM, in the
/// system's ident/systems/NAME.cc; diagnosis and `hydroid fit` find it by the system's name).
struct SystemFitEntry {
  std::string name;
  const SystemDeclaration& (*declaration)() = nullptr;
  SystemFitOutcome (*fit)(const SystemFitSetup& setup) = nullptr;
  /// FitModel adapter (single shooting) for the fit engine's own run_fit.
  std::unique_ptr<fit::FitModel> (*make_model)(const SystemFitOptions& options) = nullptr;
};

bool register_system_fit(SystemFitEntry entry);
const SystemFitEntry* find_system_fit(const std::string& name);
std::string registered_system_fit_names();

/// Reads the model options of a "model": "system" configuration (throws InputError at the option's
/// file:line:column for unknown keys, effects, methods or bad values).
SystemFitOptions parse_system_fit_options(const nlohmann::json& options, const JsonDocument& locator,
                                          const std::string& pointer = "/options");

/// A setup from a parsed configuration: options, specs, and the experiments and start file loaded.
SystemFitSetup setup_from_config(const fit::FitConfig& config);

/// Runs the fit of setup.options.system (registered). Throws InputError for configuration problems
/// (unknown system, parameter, signal or input, start outside the bounds); numerical failures come
/// back in result.success / result.message.
SystemFitOutcome run_system_fit(const SystemFitSetup& setup);

/// The engine's summary preceded by the method, step and cost lines.
std::string format_system_fit_summary(const SystemFitOutcome& outcome);

/// The engine's parameter file, with "system_fit" (method, step, segments, costs) in fit_quality.
ParameterSet to_parameter_set(const SystemFitOutcome& outcome);

// ---------------------------------------------------------------------------------------------
// Pieces shared by the templated driver (system_fitter.h)
// ---------------------------------------------------------------------------------------------

/// A fit::SignalSpec set field by field (robust to fields the engine adds).
inline fit::SignalSpec signal_spec(const std::string& name, double sigma, double weight = 1.0,
                                   const std::string& pointer = "") {
  fit::SignalSpec s;
  s.name = name;
  s.sigma = sigma;
  s.weight = weight;
  s.pointer = pointer;
  return s;
}

/// One measured output of one experiment, in residual form.
struct Channel {
  std::string name;              ///< output name
  std::size_t output = 0;        ///< index in declaration().outputs
  double factor = 1.0;           ///< weight / sigma
  int offset_parameter = -1;     ///< index of "offset.<name>" in the extended parameter vector, -1 = none
  /// [s] the sensor's first-order anti-alias filter (models/sensor/anti_alias_filter.h) that the
  /// prediction passes through before it is compared; 0 = none.
  double filter_time_constant = 0.0;
  std::vector<double> measured;  ///< SI, one per sample
};

/// The prediction of channel `c` along `trajectory` (samples at `time`, `first` its first sample):
/// the output, through the sensor's filter (at rest on the first sample), plus the sensor offset.
/// Calls `sink(k, prediction)` for every written sample k.
template <typename T, typename Sink>
void predict_channel(const Trajectory<T>& trajectory, const Channel& c, const T* theta, const std::vector<double>& time,
                     std::size_t first, Sink&& sink) {
  AntiAliasFilter<T> sensor(c.filter_time_constant);
  for (std::size_t k = 0; k < trajectory.samples(); ++k) {
    T y = sensor(trajectory.output(k, c.output), time[first + k]);
    if (c.offset_parameter >= 0) y += theta[c.offset_parameter];
    sink(k, y);
  }
}

/// An experiment prepared for one system: its mode, inputs as an InputTable in declaration order,
/// the stated initial states, the matched outputs as channels.
struct PreparedExperiment {
  std::string path;
  ModeInfo mode;  ///< the mode it is simulated in (experiment's "mode", else the option, else the default)
  std::vector<double> time;
  InputTable inputs;
  /// (state index, SI value) replacing the consistent initial state's entries (empty = at rest).
  std::vector<std::pair<std::size_t, double>> initial_state;
  std::vector<Channel> channels;
};

/// The mode `experiment` is simulated in: its conditions' "mode", else options.mode, else the
/// system's default. InputError at `pointer`/mode (or /options/mode) naming the known modes.
ModeInfo experiment_mode(const SystemDeclaration& declaration, const Experiment& experiment,
                         const SystemFitOptions& options, const JsonDocument& locator, const std::string& pointer);

/// Builds the input table (the mode's inputs: the experiment's "constant_inputs", else its recorded
/// column, else the "inputs" option), the initial-state overrides and the channels. `offset_index`
/// maps a signal with an offset to its extended parameter index. Throws InputError at `pointer` (an
/// entry's key where one is at fault) naming the experiment when a mode, input, state or signal is
/// unknown or missing, a unit has the wrong dimension, or the time has < 3 samples.
PreparedExperiment prepare_experiment(const SystemDeclaration& declaration, const Experiment& experiment,
                                      const SystemFitOptions& options, const std::vector<fit::SignalSpec>& signals,
                                      const std::map<std::string, int>& offset_index, const JsonDocument& locator,
                                      const std::string& pointer);

/// A system fit's model adapter without its system type (system_fitter.h's SystemFitModel<S> is
/// the one implementation): what diagnosis evaluates a fitted model with.
class SystemModel : public fit::FitModel {
 public:
  virtual const SystemDeclaration& declaration() const = 0;
  /// `experiment` prepared for this model (its mode, inputs, stated initial states, `signals`).
  virtual PreparedExperiment prepare(const Experiment& experiment, const std::vector<fit::SignalSpec>& signals,
                                     const JsonDocument& locator, const std::string& pointer) const = 0;
  /// Whole-record simulation of `data` with doubles at the model's step (states recorded).
  virtual SimulationStatus simulate(const PreparedExperiment& data, const std::vector<double>& theta,
                                    Trajectory<double>* out) const = 0;
};

/// Eigenvalue summary used by the automatic method choice.
struct ModeSummary {
  double slowest_lightly_damped = 0.0;  ///< [s] largest 1/|Re lambda| among lightly-damped oscillatory modes
  double fastest_growth = 0.0;          ///< [1/s] largest Re lambda (> 0: an unstable mode)
};
ModeSummary summarise_modes(const std::vector<std::complex<double>>& eigenvalues, double lightly_damped_ratio);

/// Chooses the method; `start_diverged` = the start simulation of some experiment failed.
Method choose_method(const SystemFitOptions& options, const ModeSummary& modes, double record_duration,
                     bool start_diverged, std::string* reason);

/// Automatic segment duration: 10 slowest time constants, within [20 samples, record / 2].
double automatic_segment_duration(const ModeSummary& modes, double record_duration, double sample_period);

}  // namespace hydroid::system_fit
