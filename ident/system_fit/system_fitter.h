#pragma once
// The templated driver of whole-system fits (system_fit.h describes the methods):
//
//   fit_system<S>(setup)          the fit of system type S: prepares the job, chooses step and method,
//                                 solves by single or multiple shooting, computes covariance and
//                                 quality, returns a SystemFitOutcome (engine FitJob + FitResult);
//   SystemFitModel<S>             S as a fit::FitModel (single-shooting residuals on the engine's
//                                 one parameter block), used for the quality tables and usable by
//                                 the engine's own run_fit;
//   register_system_fit<S>()      adds S to the system-fit registry under its declared name;
//                                 (through HYDROID_REGISTER_FITTED_SYSTEM in the system's one
//                                 registration file, fitted_system_registration.h).
//
//   SystemFitSetup setup;  setup.options.system = "toy";  setup.parameters = {...};  setup.signals = {...};
//   setup.estimation = {experiment};  setup.validation = {other};
//   SystemFitOutcome out = fit_system<ToyCylinder>(setup);
//   std::cout << format_system_fit_summary(out);

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "ident/core/nearest_name.h"
#include "ident/fit/problem_setup.h"
#include "ident/fit/uncertainty.h"
#include "ident/quality/null_space.h"
#include "ident/simulation/step_choice.h"
#include "ident/system_fit/shooting.h"
#include "ident/system_fit/system_fit.h"
#include "models/system/system.h"

namespace hydroid::system_fit {

/// S as a fit-engine model. Parameters: the declared table, then "offset.<signal>" entries; signals:
/// the declared outputs. add_residuals adds one single-shooting block per (experiment, signal),
/// differentiating every block entry (the engine does not tell a model which are free). Holds one
/// instance of S per declared mode (effects and structure as the options say): each experiment is
/// simulated by the instance of its mode (PreparedExperiment::mode).
template <typename S>
class SystemFitModel final : public SystemModel {
 public:
  /// Throws InputError for effects, a mode or structure choices S does not have.
  explicit SystemFitModel(const SystemFitOptions& options);

  std::string name() const override { return "system:" + S::declaration().name; }
  const SystemDeclaration& declaration() const override { return S::declaration(); }
  std::string parameter_set_model() const override { return S::declaration().name; }
  const std::vector<fit::FitParameter>& parameters() const override { return table_; }
  std::vector<fit::ModelSignal> signals() const override;
  std::vector<std::vector<std::string>> required_inputs(const std::string& signal) const override;
  void add_residuals(const Experiment& experiment, const fit::SignalSpec& signal,
                     const fit::ScaledParameters& scaling, const fit::ResidualSink& sink) const override;
  fit::SignalComparison compare(const Experiment& experiment, const fit::SignalSpec& signal,
                                const std::vector<double>& theta) const override;
  /// Predictions pass through each signal's anti-alias filter (SignalSpec::anti_alias_cutoff).
  bool models_sensor_filters() const override { return true; }
  std::map<std::string, bool> effects() const override;
  std::map<std::string, std::string> structure() const override;

  /// The instance of `mode` (a declared mode's name; "default" for a system without modes).
  const S& system(const std::string& mode) const;
  /// The instance that simulates `data` (of its mode).
  const S& system(const PreparedExperiment& data) const { return system(data.mode.name); }
  /// The options' mode (experiments without their own "mode").
  const ModeInfo& default_mode() const { return default_mode_; }
  const SystemFitOptions& options() const { return options_; }
  /// `experiment` prepared for this model (its mode, inputs, stated initial states, `signals`).
  PreparedExperiment prepare(const Experiment& experiment, const std::vector<fit::SignalSpec>& signals,
                             const JsonDocument& locator = {}, const std::string& pointer = "") const override {
    return prepare_experiment(S::declaration(), experiment, options_, signals, offset_index(), locator, pointer);
  }
  /// Whole-record simulation of `data` with doubles at the model's step (states recorded).
  SimulationStatus simulate(const PreparedExperiment& data, const std::vector<double>& theta,
                            Trajectory<double>* out) const override;
  /// RK4 step used by compare() and add_residuals (0 = one step per sample).
  void set_step(double step) { step_ = step; }
  double step() const { return step_; }
  std::map<std::string, int> offset_index() const;

 private:
  SystemFitOptions options_;
  ModeInfo default_mode_;
  std::vector<std::pair<std::string, S>> systems_;  ///< (mode name, instance), one per declared mode
  std::vector<fit::FitParameter> table_;
  double step_ = 0.0;
  // Storage the engine's residual blocks refer to (one per add_residuals call).
  mutable std::vector<std::unique_ptr<PreparedExperiment>> prepared_;
  mutable std::vector<std::unique_ptr<BlockMap>> maps_;
  mutable std::vector<std::unique_ptr<std::vector<double>>> bases_;
};

/// The fit of system type S.
template <typename S>
SystemFitOutcome fit_system(const SystemFitSetup& setup);

/// Registers S for run_system_fit under S::declaration().name.
template <typename S>
bool register_system_fit();

/// Step rule over the parameter bounds: the largest |lambda| of the state Jacobian over the
/// corners of the free parameters' bounds (at each corner's initial state) and over `states` (at
/// `theta`). Returns the step (a divisor of sample_period) and writes the worst eigenvalue and where.
template <typename S>
double worst_case_step(const S& system, const std::vector<double>& theta, const std::vector<std::size_t>& free,
                       const std::vector<double>& lower, const std::vector<double>& upper, const InputTable& inputs,
                       double sample_period, const std::vector<std::vector<double>>& states,
                       const SystemFitOptions& options, std::complex<double>* worst, std::string* where);

// ---------------------------------------------------------------------------------------------
// Implementation
// ---------------------------------------------------------------------------------------------

namespace detail {

inline InputError setup_error(const SystemFitSetup& setup, const std::string& pointer, const std::string& message) {
  if (setup.locator.file().empty()) return InputError(message);
  return setup.locator.error(pointer, message);
}

/// The options' mode, after checking effects and structure against S (InputError at /options/...).
template <typename S>
ModeInfo checked_mode(const SystemFitOptions& options, const JsonDocument& locator) {
  const SystemDeclaration& d = S::declaration();
  const std::string unsupported = options.effects.unsupported_by(d);
  auto fail = [&](const std::string& pointer, const std::string& message) -> InputError {
    if (locator.file().empty()) return InputError(message);
    return locator.error(pointer, message);
  };
  if (!unsupported.empty()) throw fail("/options/effects", unsupported);
  if (const std::string bad = d.structure_problem(options.structure); !bad.empty())
    throw fail(options.structure.size() == 1 ? "/options/" + options.structure.begin()->first : "/options", bad);
  try {
    return d.mode(options.mode);
  } catch (const std::out_of_range& e) {
    throw fail("/options/mode", e.what());
  }
}

/// Simulation of one prepared experiment with doubles (states recorded); `system` is the instance
/// of data.mode.
template <typename S>
SimulationStatus simulate_prepared(const S& system, const PreparedExperiment& data, const std::vector<double>& theta,
                                   double step, double divergence_factor, Trajectory<double>* out) {
  Rk4Options o;
  o.max_step = step;
  o.divergence_factor = divergence_factor;
  o.record_states = true;
  const InputSource<double> inputs(data.inputs);
  if (data.initial_state.empty()) return simulate_rk4(system, theta.data(), inputs, data.time, o, out);
  std::vector<double> x0(S::declaration().states.size());
  initial_state_of(system, data, theta.data(), inputs, x0.data());
  return simulate_rk4(system, theta.data(), inputs, data.time, o, out, x0.data());
}

}  // namespace detail

template <typename S>
SystemFitModel<S>::SystemFitModel(const SystemFitOptions& options)
    : options_(options), default_mode_(detail::checked_mode<S>(options, JsonDocument())) {
  const SystemDeclaration& d = S::declaration();
  if (d.modes.empty()) {
    systems_.emplace_back(d.mode("").name, make_system<S>(options.effects, "", options.structure));
  } else {
    for (const auto& m : d.modes) systems_.emplace_back(m.name, make_system<S>(options.effects, m.name, options.structure));
  }
  for (const auto& p : d.parameters) table_.push_back(fit::from_info(p, false));
  for (const auto& name : options.offsets) {
    const std::size_t j = d.output_index(name);
    table_.push_back(fit::FitParameter{"offset." + name, "b_" + name, d.outputs[j].unit, 0.0, -1.0, 1.0, 1.0,
                                       "sensor offset added to the simulated " + name, true});
  }
}

template <typename S>
const S& SystemFitModel<S>::system(const std::string& mode) const {
  for (const auto& [name, instance] : systems_)
    if (name == mode) return instance;
  throw std::logic_error("SystemFitModel: no instance of mode '" + mode + "'");  // prepare() checked the mode
}

template <typename S>
SimulationStatus SystemFitModel<S>::simulate(const PreparedExperiment& data, const std::vector<double>& theta,
                                             Trajectory<double>* out) const {
  return detail::simulate_prepared(system(data), data, theta, step_, options_.divergence_factor, out);
}

template <typename S>
std::map<std::string, std::string> SystemFitModel<S>::structure() const {
  return S::declaration().resolved_structure(options_.structure);
}

template <typename S>
std::map<std::string, int> SystemFitModel<S>::offset_index() const {
  std::map<std::string, int> out;
  const std::size_t n = S::declaration().parameters.size();
  for (std::size_t k = 0; k < options_.offsets.size(); ++k) out[options_.offsets[k]] = static_cast<int>(n + k);
  return out;
}

template <typename S>
std::vector<fit::ModelSignal> SystemFitModel<S>::signals() const {
  std::vector<fit::ModelSignal> out;
  for (const auto& o : S::declaration().outputs) out.push_back({o.name, o.unit, o.description});
  return out;
}

template <typename S>
std::vector<std::vector<std::string>> SystemFitModel<S>::required_inputs(const std::string& signal) const {
  std::vector<std::vector<std::string>> out{{signal}};
  for (const auto& in : default_mode_.inputs)
    if (options_.constant_inputs.count(in) == 0) out.push_back({in});
  return out;
}

template <typename S>
std::map<std::string, bool> SystemFitModel<S>::effects() const {
  std::map<std::string, bool> out;
  for (const auto& e : S::declaration().effects) out[effect_name(e.effect)] = options_.effects.has(e.effect);
  return out;
}

template <typename S>
void SystemFitModel<S>::add_residuals(const Experiment& experiment, const fit::SignalSpec& signal,
                                      const fit::ScaledParameters& scaling, const fit::ResidualSink& sink) const {
  prepared_.push_back(std::make_unique<PreparedExperiment>(prepare(experiment, {signal})));
  auto map = std::make_unique<BlockMap>();
  for (std::size_t i = 0; i < table_.size(); ++i) {
    map->parameter.push_back(i);
    map->scale.push_back(scaling.scale[i]);
  }
  bases_.push_back(std::make_unique<std::vector<double>>(table_.size(), 0.0));
  ShootingSettings settings;
  settings.rk4.max_step = step_;
  settings.rk4.divergence_factor = options_.divergence_factor;
  settings.divergence_residual = options_.divergence_residual;
  settings.reject_divergence = options_.reject_divergence;
  const PreparedExperiment& data = *prepared_.back();
  sink.add(new ShootingCost<S>(system(data), data, 0, data.time.size() - 1, false, false, *bases_.back(), *map,
                               settings, nullptr));
  maps_.push_back(std::move(map));
}

template <typename S>
fit::SignalComparison SystemFitModel<S>::compare(const Experiment& experiment, const fit::SignalSpec& signal,
                                                 const std::vector<double>& theta) const {
  fit::SignalComparison c;
  const SystemDeclaration& d = S::declaration();
  if (!d.find_output(signal.name) || experiment.find(signal.name) == nullptr) return c;
  const PreparedExperiment data = prepare(experiment, {signal});
  Trajectory<double> out;
  simulate(data, theta, &out);
  const Channel& ch = data.channels.front();
  c.measured = ch.measured;
  c.predicted.resize(c.measured.size());
  predict_channel(out, ch, theta.data(), data.time, 0, [&](std::size_t k, double y) { c.predicted[k] = y; });
  // After a divergence the prediction holds its last value (quality metrics stay finite).
  for (std::size_t k = out.samples(); k < c.predicted.size(); ++k) c.predicted[k] = k > 0 ? c.predicted[k - 1] : 0.0;
  for (const auto& in : data.mode.inputs) {
    if (const Signal* s = experiment.find(in)) {
      c.input_name = in;
      c.input = s->values;
      break;
    }
  }
  return c;
}

template <typename S>
double worst_case_step(const S& system, const std::vector<double>& theta, const std::vector<std::size_t>& free,
                       const std::vector<double>& lower, const std::vector<double>& upper, const InputTable& inputs,
                       double sample_period, const std::vector<std::vector<double>>& states,
                       const SystemFitOptions& options, std::complex<double>* worst, std::string* where) {
  const std::size_t n = free.size();
  const std::size_t n_states = S::declaration().states.size();
  const double t0 = inputs.time.front();
  double largest = 0.0;
  auto consider = [&](const std::vector<std::complex<double>>& eigenvalues, const std::string& at) {
    for (const auto& lambda : eigenvalues) {
      if (!std::isfinite(lambda.real()) || !std::isfinite(lambda.imag())) continue;
      if (std::abs(lambda) > largest) {
        largest = std::abs(lambda);
        *worst = lambda;
        *where = at;
      }
    }
  };
  auto corner_label = [&](const std::vector<double>& p) {
    std::string s = "parameter corner";
    for (std::size_t k = 0; k < n && k < 6; ++k) s += (p[free[k]] == lower[k] ? " lo" : " hi");
    return s + (n > 6 ? " ..." : "");
  };
  auto at_corner = [&](const std::vector<double>& p) {
    std::vector<double> x(n_states);
    system.initial_state(t0, p.data(), InputSource<double>(inputs), x.data());
    for (double v : x)
      if (!std::isfinite(v)) return;
    consider(system_eigenvalues(system, t0, x.data(), p.data(), inputs), corner_label(p));
  };
  std::vector<std::vector<double>> corners;
  if (n > 0 && n <= 10 && (std::size_t{1} << n) <= static_cast<std::size_t>(std::max(1, options.max_corner_checks))) {
    for (std::size_t mask = 0; mask < (std::size_t{1} << n); ++mask) {
      std::vector<double> p = theta;
      for (std::size_t k = 0; k < n; ++k) p[free[k]] = (mask >> k) & 1u ? upper[k] : lower[k];
      corners.push_back(p);
    }
  } else if (n > 0) {
    for (std::size_t k = 0; k < n; ++k)
      for (double v : {lower[k], upper[k]}) {
        std::vector<double> p = theta;
        p[free[k]] = v;
        corners.push_back(p);
      }
    std::mt19937 rng(7);
    while (corners.size() < static_cast<std::size_t>(options.max_corner_checks)) {
      std::vector<double> p = theta;
      for (std::size_t k = 0; k < n; ++k) p[free[k]] = (rng() & 1u) ? upper[k] : lower[k];
      corners.push_back(p);
    }
  }
  for (const auto& p : corners) at_corner(p);
  for (std::size_t k = 0; k < states.size(); ++k) {
    const auto& x = states[k];
    consider(system_eigenvalues(system, t0, x.data(), theta.data(), inputs), "start trajectory");
  }
  const double stable = largest > 0.0 ? options.stability_limit / largest : 0.0;
  const int substeps = rk4_substeps(sample_period, stable);
  return sample_period / substeps;
}

namespace detail {

inline double elapsed(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace detail

template <typename S>
SystemFitOutcome fit_system(const SystemFitSetup& setup) {
  const auto wall_start = std::chrono::steady_clock::now();
  const SystemDeclaration& d = S::declaration();
  SystemFitOptions options = setup.options;
  if (const std::string bad = options.Validate(); !bad.empty()) throw detail::setup_error(setup, "/options", bad);
  if (setup.estimation.empty()) throw detail::setup_error(setup, "/experiments", "a system fit needs at least one estimation experiment");

  SystemFitOutcome outcome;
  fit::FitJob& job = outcome.job;
  fit::FitResult& r = outcome.result;
  SystemFitReport& report = outcome.report;
  detail::checked_mode<S>(options, setup.locator);
  for (const auto& [input, value] : options.constant_inputs) {
    (void)value;
    if (!d.find_input(input))
      throw detail::setup_error(setup, "/options/inputs", "system '" + d.name + "' has no input '" + input +
                                                              "'; declared inputs: " + d.input_names());
  }
  for (const auto& o : options.offsets)
    if (!d.find_output(o))
      throw detail::setup_error(setup, "/options/offsets", "system '" + d.name + "' has no output '" + o +
                                                               "' to give an offset; outputs: " + d.output_names());
  auto model = std::make_shared<SystemFitModel<S>>(options);

  // Signals: the configured ones, else every output all estimation experiments record.
  job.notes = setup.notes;
  job.signals = setup.signals;
  for (auto& s : job.signals) fit::resolve_sigma(&s, setup.estimation, &job.notes);
  if (job.signals.empty()) {
    for (const auto& o : d.outputs) {
      bool everywhere = true;
      double sigma = 0.0;
      for (const auto& e : setup.estimation) {
        const Signal* s = e.find(o.name);
        everywhere = everywhere && s != nullptr;
        if (s != nullptr) sigma = std::max(sigma, s->noise_std);
      }
      if (everywhere) job.signals.push_back(signal_spec(o.name, sigma > 0.0 ? sigma : 1.0, 1.0, "/signals"));
    }
    job.notes.push_back("no \"signals\" given: matching every recorded output with its sidecar noise as sigma (1 SI unit if none)");
    if (job.signals.empty())
      throw detail::setup_error(setup, "/signals", "the estimation experiments record none of the outputs of '" + d.name +
                                                       "' (" + d.output_names() + ")");
  }
  for (const auto& s : job.signals) {
    fit::require_representable_measurements(s, setup.estimation);
    fit::require_representable_measurements(s, setup.validation);
  }
  for (const auto& s : job.signals) {
    if (!d.find_output(s.name)) {
      std::vector<std::string> names;
      for (const auto& o : d.outputs) names.push_back(o.name);
      const std::string near = nearest_name(s.name, names);
      throw detail::setup_error(setup, s.pointer, "unknown signal \"" + s.name + "\" of system " + d.name +
                                                      (near.empty() ? "" : " (did you mean \"" + near + "\"?)") +
                                                      "; outputs: " + d.output_names());
    }
  }

  // Parameters: the declared table (+ offsets), start file, then the configuration's entries.
  std::vector<std::string> names;
  for (const auto& info : model->parameters()) {
    fit::ParameterState p;
    p.info = info;
    p.value = info.default_value;
    p.free = false;
    p.lower = info.lower;
    p.upper = info.upper;
    p.scale = info.scale;
    if (setup.start)
      if (const Parameter* s = setup.start->find(info.name)) p.value = s->value;
    names.push_back(info.name);
    job.parameters.push_back(p);
  }
  // Offsets: bounds and scale from the signal's sigma.
  for (const auto& o : options.offsets) {
    double sigma = 1.0;
    for (const auto& s : job.signals)
      if (s.name == o) sigma = s.sigma;
    fit::ParameterState& p = job.parameters[static_cast<std::size_t>(job.index("offset." + o))];
    p.lower = -options.offset_bound_sigmas * sigma;
    p.upper = options.offset_bound_sigmas * sigma;
    p.scale = sigma;
    p.free = true;
  }
  for (const auto& spec : setup.parameters) {
    const int i = job.index(spec.name);
    if (i < 0) {
      const std::string near = nearest_name(spec.name, names);
      throw detail::setup_error(setup, spec.pointer, "unknown parameter \"" + spec.name + "\" of system " + d.name +
                                                         (near.empty() ? "" : " (did you mean \"" + near + "\"?)") +
                                                         "; declared: " + d.parameter_names());
    }
    fit::ParameterState& p = job.parameters[static_cast<std::size_t>(i)];
    p.pointer = spec.pointer;
    p.free = spec.free;
    if (spec.start) p.value = *spec.start;
    if (spec.lower) p.lower = *spec.lower;
    if (spec.upper) p.upper = *spec.upper;
    if (spec.scale) p.scale = *spec.scale;
  }
  std::vector<std::size_t> free;
  for (std::size_t i = 0; i < job.parameters.size(); ++i) {
    fit::ParameterState& p = job.parameters[i];
    if (p.scale <= 0.0) p.scale = 1.0;
    if (p.free && !(p.lower < p.upper))
      throw detail::setup_error(setup, p.pointer, fmt::format("parameter \"{}\": lower bound {:.6g} is not below upper bound {:.6g} {}",
                                                              p.info.name, p.lower, p.upper, p.info.unit));
    if (p.value < p.lower || p.value > p.upper)
      throw detail::setup_error(setup, p.pointer.empty() ? "/free" : p.pointer,
                                fmt::format("the start value of \"{}\", {:.6g} {}, is outside [{:.6g}, {:.6g}]{}", p.info.name,
                                            p.value, p.info.unit, p.lower, p.upper,
                                            p.free ? "; move the start or widen the bounds" : " (its domain)"));
    if (p.free) free.push_back(i);
  }
  if (free.empty()) throw detail::setup_error(setup, "/free", "no free parameter: name at least one in \"free\"");

  job.config_path = setup.config_path;
  job.locator = setup.locator;
  job.estimation = setup.estimation;
  job.validation = setup.validation;
  job.loss = setup.loss;
  job.solver = setup.solver;
  job.configuration = setup.configuration;

  // Prepared experiments.
  std::vector<PreparedExperiment> estimation;
  for (std::size_t k = 0; k < setup.estimation.size(); ++k)
    estimation.push_back(model->prepare(setup.estimation[k], job.signals, setup.locator, json_pointer("/experiments", k)));
  for (std::size_t k = 0; k < setup.validation.size(); ++k)
    model->prepare(setup.validation[k], job.signals, setup.locator, json_pointer("/validation", k));
  // The first estimation experiment of every mode in use: the step rule and the modes of the
  // method choice look at each (a closed loop's controller moves the eigenvalues).
  std::vector<const PreparedExperiment*> mode_representatives;
  for (const auto& e : estimation) {
    bool seen = false;
    for (const auto* r : mode_representatives) seen = seen || r->mode.name == e.mode.name;
    if (!seen) mode_representatives.push_back(&e);
  }

  const std::vector<double> start = job.values();
  r.start = start;
  const PreparedExperiment& first = estimation.front();
  const double period = (first.time.back() - first.time.front()) / static_cast<double>(first.time.size() - 1);

  // Start simulations (one step per sample is enough for the state samples the step rule needs;
  // the real step follows).
  std::vector<double> lower, upper;
  for (std::size_t i : free) {
    const double lo = job.parameters[i].lower, hi = job.parameters[i].upper;
    if (options.step_box > 0.0) {
      const double reach = options.step_box * std::max(std::abs(start[i]), 1e-2 * (hi - lo));
      lower.push_back(std::max(lo, start[i] - reach));
      upper.push_back(std::min(hi, start[i] + reach));
    } else {
      lower.push_back(lo);
      upper.push_back(hi);
    }
  }
  const std::size_t n_states = d.states.size();
  auto sample_states = [&](const Trajectory<double>& t) {
    std::vector<std::vector<double>> out;
    const std::size_t count = t.samples();
    for (std::size_t q = 0; q < 16 && count > 0; ++q) {
      const std::size_t k = q * (count - 1) / 15;
      out.emplace_back(t.states.begin() + static_cast<std::ptrdiff_t>(k * n_states),
                       t.states.begin() + static_cast<std::ptrdiff_t>((k + 1) * n_states));
    }
    return out;
  };
  double step = options.step;
  if (step > 0.0) {
    report.step_reason = "given";
  } else {
    // Per mode in use: eigenvalues along a start simulation at the rule's step from the start's
    // initial state; the smallest step over the modes.
    step = std::numeric_limits<double>::infinity();
    for (const PreparedExperiment* e : mode_representatives) {
      const S& system = model->system(*e);
      std::vector<double> x0(n_states);
      initial_state_of(system, *e, start.data(), InputSource<double>(e->inputs), x0.data());
      const StepChoice initial = choose_rk4_step(system, start.data(), e->inputs, period,
                                                 StepChoiceOptions{options.stability_limit, 0.0}, x0.data());
      Trajectory<double> t;
      detail::simulate_prepared(system, *e, start, initial.step, options.divergence_factor, &t);
      std::complex<double> worst;
      std::string where;
      const double h = worst_case_step(system, start, free, lower, upper, e->inputs, period, sample_states(t), options,
                                       &worst, &where);
      if (h < step) {
        report.fastest_eigenvalue = worst;
        report.step_reason = where + (mode_representatives.size() > 1 ? " in mode " + e->mode.name : std::string());
      }
      step = std::min(step, h);
    }
    report.step_reason = fmt::format(
        "|lambda|max = {:.4g} 1/s at the {} (worst over {} {} and the start trajectory)",
        std::abs(report.fastest_eigenvalue), report.step_reason,
        free.size() <= 10 ? (1 << free.size()) : options.max_corner_checks,
        options.step_box > 0.0 ? fmt::format("corners of the box +-{:g} around the start", options.step_box)
                               : std::string("bound corners"));
  }
  report.step = step;
  report.substeps = rk4_substeps(period, step);
  model->set_step(step);
  job.model = model;

  // Start simulations at the chosen step: divergence and segment starts.
  bool start_diverged = false;
  std::vector<Trajectory<double>> start_runs(estimation.size());
  for (std::size_t k = 0; k < estimation.size(); ++k) {
    const SimulationStatus s = detail::simulate_prepared(model->system(estimation[k]), estimation[k], start, step,
                                                         options.divergence_factor, &start_runs[k]);
    if (!s.ok) {
      start_diverged = true;
      report.notes.push_back("start simulation of " + estimation[k].path + ": " + s.message);
    }
    report.record_duration = std::max(report.record_duration, estimation[k].time.back() - estimation[k].time.front());
  }
  // Modes at the initial state and along the start simulation: at rest a regularised Coulomb
  // friction acts as a stiff damper and hides the oil column's resonance that shows once moving;
  // the slowest lightly-damped mode over all these states decides.
  std::vector<std::complex<double>> eigenvalues;
  for (const PreparedExperiment* e : mode_representatives) {
    const S& system = model->system(*e);
    const double t0 = e->time.front();
    std::vector<double> x0(n_states);
    initial_state_of(system, *e, start.data(), InputSource<double>(e->inputs), x0.data());
    const auto at_start = system_eigenvalues(system, t0, x0.data(), start.data(), e->inputs);
    eigenvalues.insert(eigenvalues.end(), at_start.begin(), at_start.end());
    const Trajectory<double>& run = start_runs[static_cast<std::size_t>(e - estimation.data())];
    for (const auto& x : sample_states(run)) {
      const auto more = system_eigenvalues(system, t0, x.data(), start.data(), e->inputs);
      eigenvalues.insert(eigenvalues.end(), more.begin(), more.end());
    }
  }
  const ModeSummary modes = summarise_modes(eigenvalues, options.lightly_damped_ratio);
  report.slowest_time_constant = modes.slowest_lightly_damped;
  report.method = choose_method(options, modes, report.record_duration, start_diverged, &report.method_reason);
  job.notes.push_back(std::string("method: ") + method_name(report.method) + " (" + report.method_reason + ")");
  job.notes.push_back(fmt::format("RK4 step {:.4g} s ({} per sample): {}", step, report.substeps, report.step_reason));

  // The problem.
  BlockMap map;
  std::vector<double> z;
  for (std::size_t i : free) {
    map.parameter.push_back(i);
    map.scale.push_back(job.parameters[i].scale);
    z.push_back(start[i] / job.parameters[i].scale);
  }
  const std::vector<double> base = start;
  ShootingSettings settings;
  settings.rk4.max_step = step;
  settings.rk4.divergence_factor = options.divergence_factor;
  settings.continuity_tolerance = options.continuity_tolerance;
  settings.divergence_residual = options.divergence_residual;
  settings.reject_divergence = options.reject_divergence;
  EvaluationCounters counters;

  ceres::Problem::Options problem_options;
  ceres::Problem problem(problem_options);
  ceres::LossFunction* loss = nullptr;
  // Every parameter block (theta, then the segment states s_j in record and segment order) in one
  // buffer, so that their addresses ascend in that order: ceres::Covariance orders the Jacobian's
  // columns by block address (covariance_impl.cc sorts the blocks by pointer), and blocks from the
  // heap gave standard errors whose last digits depended on where malloc put them (under mpirun,
  // where MPI_Init changes the heap, the same fit's standard errors differed in the 16th digit).
  // Reserved for the most segments a record can have (3 samples each), so it never moves.
  const bool multiple = report.method == Method::kMultipleShooting;
  std::vector<double> blocks_storage;
  {
    std::size_t capacity = z.size();
    if (multiple)
      for (const PreparedExperiment& e : estimation) capacity += (e.time.size() / 3 + 2) * n_states;
    blocks_storage.reserve(capacity);
  }
  blocks_storage.assign(z.begin(), z.end());
  double* const theta_block = blocks_storage.data();
  auto new_block = [&](std::size_t size) {
    if (blocks_storage.size() + size > blocks_storage.capacity())
      throw std::logic_error("system fit: more segment states than reserved");
    blocks_storage.resize(blocks_storage.size() + size);
    return blocks_storage.data() + blocks_storage.size() - size;
  };
  std::vector<ShootingCost<S>*> costs;
  struct SegmentBlocks {
    double* start = nullptr;
    double* next = nullptr;
  };
  std::vector<SegmentBlocks> segment_blocks;
  if (multiple) {
    report.segment_duration = options.segment_duration > 0.0
                                  ? options.segment_duration
                                  : automatic_segment_duration(modes, report.record_duration, period);
    for (std::size_t k = 0; k < estimation.size(); ++k) {
      const PreparedExperiment& e = estimation[k];
      const std::size_t samples = e.time.size();
      const std::size_t length = std::max<std::size_t>(
          3, static_cast<std::size_t>(std::llround(report.segment_duration / period)));
      std::vector<std::size_t> bounds{0};
      while (bounds.back() + length < samples - 1) bounds.push_back(bounds.back() + length);
      if (bounds.size() > 1 && samples - 1 - bounds.back() < length / 2) bounds.pop_back();  // no runt segment
      bounds.push_back(samples - 1);
      // Segment start states: the start simulation, measured states overwriting.
      const Trajectory<double>& run = start_runs[k];
      std::vector<double*> starts(bounds.size() - 1, nullptr);
      for (std::size_t j = 1; j + 1 < bounds.size(); ++j) {
        const std::size_t sample = bounds[j];
        const std::size_t row = std::min(sample, run.samples() - 1);
        double* s = new_block(n_states);
        for (std::size_t i = 0; i < n_states; ++i) {
          double x = run.state(row, i);
          if (options.measured_initial_states)
            for (const auto& ch : e.channels)
              if (ch.name == d.states[i].name && ch.offset_parameter < 0) x = ch.measured[sample];
          s[i] = x / d.states[i].scale;
        }
        starts[j] = s;
      }
      for (std::size_t j = 0; j + 1 < bounds.size(); ++j) {
        const bool has_start = j > 0, has_next = j + 2 < bounds.size();
        auto* cost = new ShootingCost<S>(model->system(e), e, bounds[j], bounds[j + 1], has_start, has_next, base, map,
                                         settings, &counters);
        std::vector<double*> blocks{theta_block};
        if (has_start) blocks.push_back(starts[j]);
        if (has_next) blocks.push_back(starts[j + 1]);
        loss = fit::make_loss(setup.loss);
        problem.AddResidualBlock(cost, loss, blocks);
        costs.push_back(cost);
        segment_blocks.push_back({has_start ? starts[j] : nullptr, has_next ? starts[j + 1] : nullptr});
      }
      report.segments += static_cast<int>(bounds.size() - 1);
    }
  } else {
    for (const auto& e : estimation) {
      auto* cost = new ShootingCost<S>(model->system(e), e, 0, e.time.size() - 1, false, false, base, map, settings,
                                       &counters);
      problem.AddResidualBlock(cost, fit::make_loss(setup.loss), theta_block);
      costs.push_back(cost);
      segment_blocks.push_back({});
    }
  }
  for (std::size_t b = 0; b < free.size(); ++b)
    fit::set_scaled_bounds(&problem, theta_block, static_cast<int>(b), job.parameters[free[b]]);

  // Multiple shooting: segment-state blocks couple only neighbours, a sparse problem.
  const bool sparse = ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ||
                      ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE);
  ceres::Solver::Options so = fit::solver_options(
      setup.solver, !multiple ? ceres::DENSE_QR : sparse ? ceres::SPARSE_NORMAL_CHOLESKY : ceres::DENSE_SCHUR);
  if (multiple && sparse)
    so.sparse_linear_algebra_library_type = ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)
                                                ? ceres::SUITE_SPARSE
                                                : ceres::EIGEN_SPARSE;
  report.linear_solver = ceres::LinearSolverTypeToString(so.linear_solver_type);

  // Cost of the plain least-squares problem (no robust loss) at the current blocks.
  auto plain_cost = [&]() {
    double total = 0.0;
    for (std::size_t c = 0; c < costs.size(); ++c) {
      std::vector<double> res(static_cast<std::size_t>(costs[c]->num_residuals()));
      const SegmentBlocks& sb = segment_blocks[c];
      costs[c]->residuals_at(theta_block, sb.start, sb.next, res.data());
      for (double v : res) total += 0.5 * v * v;
    }
    return total;
  };
  r.initial_cost = plain_cost();
  ceres::Solve(so, &problem, &r.summary);
  report.iterations = std::max<int>(0, static_cast<int>(r.summary.iterations.size()) - 1);
  r.global_method = "none";
  r.cost = plain_cost();
  r.estimate = start;
  for (std::size_t b = 0; b < free.size(); ++b) r.estimate[free[b]] = theta_block[b] * map.scale[b];
  if (!std::isfinite(r.cost) || r.summary.termination_type == ceres::FAILURE) {
    r.success = false;
    r.message = "the solver failed: " + r.summary.message + fmt::format(" (cost {})", r.cost);
  } else {
    r.success = true;
    r.message = r.summary.message;
  }
  const int iterations = std::max(1, report.iterations);
  r.residual_evaluations_per_iteration = static_cast<double>(r.summary.num_residual_evaluations) / iterations;
  r.jacobian_evaluations_per_iteration = static_cast<double>(r.summary.num_jacobian_evaluations) / iterations;
  if (r.summary.termination_type == ceres::NO_CONVERGENCE)
    r.warnings.push_back(fmt::format("the solver stopped at the iteration limit ({}) before converging",
                                     setup.solver.max_iterations));
  if (multiple) {
    double defect = 0.0;
    for (std::size_t c = 0; c < costs.size(); ++c) {
      const SegmentBlocks& sb = segment_blocks[c];
      if (sb.next == nullptr) continue;
      std::vector<double> res(static_cast<std::size_t>(costs[c]->num_residuals()));
      costs[c]->residuals_at(theta_block, sb.start, sb.next, res.data());
      for (std::size_t i = res.size() - n_states; i < res.size(); ++i)
        defect = std::max(defect, std::abs(res[i]) * options.continuity_tolerance);
    }
    report.max_continuity_defect = defect;
    if (defect > 100.0 * options.continuity_tolerance)
      r.warnings.push_back(fmt::format("multiple shooting: largest continuity defect {:.3g} state scales: the "
                                       "segments do not join into one trajectory",
                                       defect));
  }

  // Uncertainty: covariance of the theta block (marginal over segment states), scaled to SI by the
  // residual variance; the degrees of freedom count every unknown (segment states too).
  r.residuals = problem.NumResiduals();
  r.free_count = static_cast<int>(free.size());
  const int unknowns = problem.NumParameters();
  r.residual_variance = fit::residual_variance(r.cost, r.residuals, unknowns);
  std::vector<fit::UncertainParameter> uncertain;
  for (std::size_t b = 0; b < free.size(); ++b) {
    const fit::ParameterState& p = job.parameters[free[b]];
    r.free_names.push_back(p.info.name);
    uncertain.push_back({p.info.name, r.estimate[free[b]], p.lower, p.upper, map.scale[b]});
  }
  const int nf = static_cast<int>(free.size());
  std::optional<Eigen::MatrixXd> cov_z = fit::solver_covariance(&problem, theta_block, nf, multiple && sparse);
  if (!cov_z && multiple && sparse && unknowns <= 3000) cov_z = fit::solver_covariance(&problem, theta_block, nf, false);
  const std::string why_no_covariance =
      cov_z ? std::string()
            : "the covariance is rank deficient at the estimate" +
                  [&] {
                    const std::string d = quality::rank_deficiency(problem, {theta_block}, r.free_names);
                    return d.empty() ? std::string(" (no single direction stands out; parameters nearly collinear)")
                                     : ": " + d;
                  }();
  fit::Uncertainty u = fit::uncertainty(uncertain, cov_z, r.residual_variance, why_no_covariance);
  // The rank check needs the dense Jacobian: single shooting only (its columns are theta's; a
  // multiple-shooting Jacobian adds a column per segment state).
  if (!multiple) {
    const Eigen::MatrixXd jacobian = fit::problem_jacobian(&problem);
    if (jacobian.cols() == nf)
      for (auto& w : fit::rank_warnings(jacobian, r.free_names)) u.warnings.push_back(std::move(w));
  }
  r.covariance = std::move(u.covariance);
  r.standard_error = std::move(u.standard_error);
  r.correlation = std::move(u.correlation);
  for (auto& w : u.warnings) r.warnings.push_back(std::move(w));
  if (counters.diverged > 0)
    report.notes.push_back(fmt::format("{} block evaluation(s) diverged and were penalised", counters.diverged));

  // Quality: whole-record simulations from the consistent initial state (also after multiple shooting).
  r.estimation_quality = fit::evaluate_quality(job, job.estimation, r.estimate);
  r.validation_quality = fit::evaluate_quality(job, job.validation, r.estimate);

  report.double_simulations = counters.double_runs;
  report.jet_simulations = counters.jet_runs;
  report.double_seconds = counters.double_seconds;
  report.jet_seconds = counters.jet_seconds;
  report.jet_width = counters.jet_width;
  report.jacobian_passes = counters.jet_runs > 0 ? static_cast<int>(counters.jet_passes / counters.jet_runs) : 0;
  report.bytes_per_sample = counters.bytes_per_sample;
  if (counters.double_runs > 0 && counters.jet_runs > 0)
    report.jacobian_cost_ratio =
        (counters.jet_seconds / counters.jet_runs) / (counters.double_seconds / counters.double_runs);
  report.wall_seconds = detail::elapsed(wall_start);
  return outcome;
}

template <typename S>
bool register_system_fit() {
  static_assert(check_system<S>());
  SystemFitEntry entry;
  entry.name = S::declaration().name;
  entry.declaration = &S::declaration;
  entry.fit = &fit_system<S>;
  entry.make_model = [](const SystemFitOptions& options) -> std::unique_ptr<fit::FitModel> {
    return std::make_unique<SystemFitModel<S>>(options);
  };
  return register_system_fit(std::move(entry));
}

}  // namespace hydroid::system_fit
