#pragma once
// What `hydroid fit` can fit: a model names its parameters (one table), the signals it predicts, the
// experiment signals it needs, and adds Ceres residual blocks for one experiment and signal.
//
// The engine (ident/fit/fit_engine.h) owns ONE parameter block per fit, holding every parameter of
// the model's table in scaled units z_i = theta_i / s_i (s_i = scale). Fixed entries are held by a
// SubsetManifold, bounds are set in scaled units. Residual functors therefore read
// theta_i = z_i * s_i (see ScaledParameters) and divide their residual by the noise sigma.

#include <ceres/ceres.h>

#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ident/data/experiment.h"
#include "ident/core/json_document.h"
#include "ident/fit/signal_spec.h"
#include "models/core/parameter_info.h"

namespace hydroid::fit {

/// One row of a fit model's parameter table (owned strings: tables of variants are built at run time).
struct FitParameter {
  std::string name;         ///< as in configurations and parameter files
  std::string symbol;       ///< notation of the source
  std::string unit;         ///< SI
  double default_value;     ///< SI start value (or fixed constant)
  double lower;             ///< default fit bound, SI
  double upper;             ///< default fit bound, SI
  double scale;             ///< typical magnitude (> 0), solver units
  std::string description;  ///< one line
  bool default_free;        ///< free when a configuration does not say (false = fixed constant)
};

/// A component table row as a fit parameter (optionally renamed).
FitParameter from_info(const ParameterInfo& info, bool default_free, const std::string& rename = "");

/// A component table row as the fit parameter "component.field", the name the systems use for it
/// (e.g. "valve.delay"), so that a component fit's parameter file starts or fixes a system's
/// parameters as it is. `field` replaces the row's name (e.g. "coulomb_force_negative").
FitParameter component_parameter(const std::string& component, const ParameterInfo& info, bool default_free,
                                 const std::string& field = "");

/// theta_i = z_i * s_i, the bridge from the engine's scaled block to SI values inside functors.
struct ScaledParameters {
  std::vector<double> scale;
  template <typename T>
  T operator()(const T* z, int i) const {
    return z[i] * T(scale[static_cast<std::size_t>(i)]);
  }
};

struct ModelSignal {
  std::string name;         ///< name used in the configuration's "signals"
  std::string unit;         ///< SI
  std::string description;
};

/// Measured and predicted values of one signal over one experiment (for quality metrics).
struct SignalComparison {
  std::vector<double> measured;
  std::vector<double> predicted;
  std::string input_name;    ///< the input the residual should be independent of ("" = none)
  std::vector<double> input;
  /// Optional: the quantity whose norm scales the relative error ||measured - predicted|| / ||reference||
  /// (e.g. the measured actuator force of an inverse model); empty = no relative error.
  std::string reference_name;
  std::vector<double> reference;
};

/// Where residuals go: the problem, the engine's block, the loss (may be null; the problem owns it).
struct ResidualSink {
  ceres::Problem* problem = nullptr;
  double* block = nullptr;
  ceres::LossFunction* loss = nullptr;
  void add(ceres::CostFunction* cost) const { problem->AddResidualBlock(cost, loss, block); }
};

class FitModel {
 public:
  virtual ~FitModel() = default;
  virtual std::string name() const = 0;
  /// The parameter table; its order is the order of the engine's block.
  virtual const std::vector<FitParameter>& parameters() const = 0;
  virtual std::vector<ModelSignal> signals() const = 0;
  /// Experiment signals needed to predict `signal`: each entry lists alternatives (any one suffices,
  /// a "+"-joined entry means all of them, e.g. {"F", "pA+pB"}).
  virtual std::vector<std::vector<std::string>> required_inputs(const std::string& signal) const = 0;
  /// Adds the residual blocks of `signal` in `experiment`; residuals are multiplied by
  /// signal.residual_factor() (weight / sigma).
  virtual void add_residuals(const Experiment& experiment, const SignalSpec& signal, const ScaledParameters& scaling,
                             const ResidualSink& sink) const = 0;
  /// Measured and predicted `signal` at SI parameters `theta` (table order).
  virtual SignalComparison compare(const Experiment& experiment, const SignalSpec& signal,
                                   const std::vector<double>& theta) const = 0;
  /// Whether predictions pass through the signals' sensor filters (SignalSpec::anti_alias_cutoff);
  /// a fit of a model that does not refuses a configuration that declares one.
  virtual bool models_sensor_filters() const { return false; }
  /// Parameters searched by an outer 1-D profile (grid, then a finer grid around the best) instead of
  /// by Ceres, because the cost is not smooth in them (e.g. a sampled pure delay).
  virtual std::vector<std::string> profiled_parameters() const { return {}; }
  /// Effect switches to record in the parameter file.
  virtual std::map<std::string, bool> effects() const { return {}; }
  /// Structure options of the model with their choices, for the parameter file's "structure"
  /// (whole-system fits: the system's declared options; others: none).
  virtual std::map<std::string, std::string> structure() const { return {}; }
  /// Quantities computed from the estimate that the parameter file should carry as fixed entries
  /// (e.g. an opening table's values from its log-increments): name, value, unit, description.
  struct Derived {
    std::string name;
    double value;
    std::string unit;
    std::string description;
  };
  virtual std::vector<Derived> derived(const std::vector<double>& theta) const {
    (void)theta;
    return {};
  }
  /// Name of the model written to the parameter file ("friction", "valve_dynamics", ...).
  virtual std::string parameter_set_model() const { return name(); }
  /// Called once with the estimation data before the parameters are resolved: options whose default
  /// depends on the data are settled here, each decision appended to `notes` (printed in the summary).
  virtual void adapt_to_data(const std::vector<Experiment>& estimation, std::vector<std::string>* notes) {
    (void)estimation;
    (void)notes;
  }
  /// The options as used (defaults and data-driven values included), stored in the parameter file's
  /// fit_quality.options; null = nothing to store.
  virtual nlohmann::json resolved_options() const { return nullptr; }
  /// Appended to the "unknown parameter" error for `name` (e.g. why an option removed it).
  virtual std::string unknown_parameter_hint(const std::string& name) const {
    (void)name;
    return "";
  }
};

/// Builds the model of the fit kind `name` (ident/fit/fit_kind.h) with its configuration `options`
/// (the config's "options" object; `locator` and the pointers locate them for errors). Throws
/// InputError for an unknown name (suggesting the nearest), a kind the engine cannot fit, or bad options.
std::unique_ptr<FitModel> make_fit_model(const std::string& name, const nlohmann::json& options,
                                         const JsonDocument& locator, const std::string& name_pointer,
                                         const std::string& options_pointer);

/// The registered fit kinds (ident/fit/fit_kind.h) by name, with a one-line description each.
std::vector<std::pair<std::string, std::string>> fit_model_names();


/// Central-difference derivative of x over time t (one-sided at the ends), for signals a model may
/// derive when they are not recorded (e.g. acceleration from velocity).
std::vector<double> differentiate(const std::vector<double>& t, const std::vector<double>& x);

}  // namespace hydroid::fit
