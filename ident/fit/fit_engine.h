#pragma once
// The fit engine: a validated FitJob (model, data, parameters, signals, options) -> FitResult
// (estimate, standard errors, correlation, global-stage and profile reports, quality, Ceres summary).
//
// Stages of run_fit:
//   1. global stage (optional): Latin-hypercube multistart, each start polished by a short Ceres run,
//      or an NLopt global method (GN_CRS2_LM, GN_DIRECT_L, G_MLSL_LDS) on the cost, optionally followed
//      by LN_BOBYQA; the best point starts
//   2. the local Ceres solve (trust region, bounds, scaled parameters, residuals in sigma units);
//   3. profiled parameters (a pure delay): the cost minimised over the others at each point of a coarse
//      grid over the bounds, then of a fine grid around the best; the profile is reported;
//   4. uncertainty: ceres::Covariance (DENSE_SVD) of the scaled block, scaled by the residual
//      variance s^2 = 2 cost / (m - n), standard errors, correlation; warnings for |corr| > 0.95 and
//      for null-space directions of the Jacobian (singular values below 1e-7 of the largest);
//   5. quality metrics per experiment and signal (ident/quality/fit_quality.h).

#include <Eigen/Dense>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "ident/core/task_runner.h"
#include "ident/data/experiment.h"
#include "ident/fit/fit_config.h"
#include "ident/fit/fit_model.h"
#include "ident/fit/parameter_state.h"
#include "ident/params/parameter_set.h"
#include "ident/quality/fit_quality.h"

namespace hydroid::fit {

struct FitJob {
  std::string config_path;
  JsonDocument locator;
  std::shared_ptr<const FitModel> model;
  std::vector<Experiment> estimation;
  std::vector<Experiment> validation;
  std::vector<ParameterState> parameters;  ///< model table order
  std::vector<SignalSpec> signals;
  LossSpec loss;
  GlobalSpec global;
  SolverSpec solver;
  ProfileSpec profile;
  nlohmann::json configuration;  ///< stored in the parameter file
  std::vector<std::string> notes;  ///< decisions taken while preparing (defaults used, derived signals)

  std::vector<double> values() const;
  int index(const std::string& name) const;  ///< -1 if absent
};

/// Checks the configuration against the model and the data and builds the job. Throws InputError
/// naming the configuration file, line:column and JSON pointer for: unknown model, parameter or
/// signal (with the nearest name), start values outside bounds, missing signals an experiment needs,
/// and free parameters the data cannot inform (zero Jacobian column at the start).
/// A signal configured without "sigma" takes the sensor noise its estimation data's sidecar states
/// for the channel of the same name (first experiment that states one), else keeps 1 (SI unit);
/// either way a note says which.
void resolve_sigma(SignalSpec* spec, const std::vector<Experiment>& estimation, std::vector<std::string>* notes);

/// A measured value more than this many sigma from zero cannot enter a least-squares cost: its
/// square (1e300) summed over a record would overflow, and the solver fails with its own jargon.
constexpr double kMaxMeasurementInSigmas = 1e150;

/// Throws InputError naming the file, the sample (from 1) and its time when a value of the fitted
/// signal `spec` (sigma resolved) in `experiments` is beyond kMaxMeasurementInSigmas sigma: a
/// 1e308 sample is bad input, not a fit that fails.
void require_representable_measurements(const SignalSpec& spec, const std::vector<Experiment>& experiments);

FitJob prepare_fit(const FitConfig& config, std::vector<Experiment> estimation, std::vector<Experiment> validation,
                   const ParameterSet* start = nullptr);

/// Loads the experiments and the start file named by the configuration, then prepare_fit.
FitJob prepare_fit(const FitConfig& config);

struct StartReport {
  std::vector<double> start;  ///< SI, all parameters
  std::vector<double> optimum;
  double cost = 0.0;
};

struct ProfilePoint {
  double value = 0.0;  ///< SI value of the profiled parameter
  double cost = 0.0;   ///< minimum over the other parameters
};

struct FitResult {
  bool success = false;
  std::string message;            ///< reason when !success, Ceres' message otherwise
  std::vector<double> start;      ///< SI
  std::vector<double> estimate;   ///< SI, all parameters (table order)
  std::vector<std::optional<double>> standard_error;  ///< free parameters only
  std::vector<std::string> free_names;
  Eigen::MatrixXd covariance;     ///< SI, free parameters (order of free_names)
  Eigen::MatrixXd correlation;
  double initial_cost = 0.0;      ///< at the configured start
  double cost = 0.0;              ///< 1/2 sum r^2 (before the loss, r in sigma units)
  int residuals = 0;              ///< m
  int free_count = 0;             ///< n
  double residual_variance = 1.0; ///< s^2 = 2 cost / (m - n)
  ceres::Solver::Summary summary; ///< final local solve
  double residual_evaluations_per_iteration = 0.0;
  double jacobian_evaluations_per_iteration = 0.0;
  std::string global_method;      ///< "none", "multistart", "nlopt GN_CRS2_LM", ...
  std::vector<StartReport> starts;  ///< multistart: every start; nlopt: one entry
  int global_evaluations = 0;
  std::string profiled_parameter;
  std::vector<ProfilePoint> profile;
  double profile_curvature = 0.0;  ///< k of cost ~ c0 + k (p - p0)^2 around the fine-grid optimum
  std::vector<std::string> warnings;
  std::vector<quality::SignalQuality> estimation_quality;
  std::vector<quality::SignalQuality> validation_quality;
};

struct RunOptions {
  std::ostream* progress = nullptr;  ///< per-iteration lines (iteration, cost, step, elapsed); null = silent
  /// Where the multistart's starts are solved: null = one after the other here; apps/ gives one
  /// that spreads them over MPI ranks (ident/core/task_runner.h). The best start is picked in
  /// start order either way, so the estimate is the same.
  const TaskRunner* task_runner = nullptr;
};

FitResult run_fit(const FitJob& job, const RunOptions& options = {});

/// Cost 1/2 sum r^2 (r in sigma units, without the robust loss) at SI parameters `theta`.
double evaluate_cost(const FitJob& job, const std::vector<double>& theta);

/// Quality rows of `experiments` at SI parameters `theta`.
std::vector<quality::SignalQuality> evaluate_quality(const FitJob& job, const std::vector<Experiment>& experiments,
                                                     const std::vector<double>& theta);

/// The parameter file of a fit: values, units, free/fixed, standard errors, bounds, provenance
/// (datasets with sha256, configuration), fit quality and correlation.
ParameterSet to_parameter_set(const FitJob& job, const FitResult& result);

/// The printed summary: parameters with standard errors, global stage, profile, warnings, quality tables.
std::string format_fit_summary(const FitJob& job, const FitResult& result);

}  // namespace hydroid::fit
