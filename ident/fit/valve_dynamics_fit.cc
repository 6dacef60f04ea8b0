#include "ident/fit/valve_dynamics_fit.h"

#include "ident/core/nearest_name.h"
#include "models/system/declaration.h"
#include "models/system/input_source.h"
#include "models/system/rk4.h"
#include "models/system/trajectory.h"
#include "models/valve/valve_dynamics.h"

namespace hydroid::fit {
namespace {

constexpr int kParameters = 4;  // wnv, zeta_v, D, Sr (kValveDynamicsFields order)

/// The spool on its own as a system of models/system/system.h: states x, v; input u; output x.
class SpoolSystem {
 public:
  static const SystemDeclaration& declaration() {
    static const SystemDeclaration d = [] {
      SystemDeclaration d;
      d.name = "valve_spool";
      d.description = "valve spool dynamics (valve_dynamics.h) driven by the command u";
      d.states = {{"x", "1", 1.0, "normalised spool position"}, {"valve.v", "1/s", 100.0, "spool lag state"}};
      d.inputs = {{"u", "1", "valve command"}};
      d.outputs = {{"x", "1", "spool position"}};
      for (const auto& row : kValveDynamicsParameters) d.parameters.push_back(row);
      return d;
    }();
    return d;
  }
  SpoolSystem(ValveDynamicsEffects effects, ValveDynamicsSmoothing smoothing)
      : effects_(effects), smoothing_(smoothing) {}

  template <typename T>
  void derivatives(T t, const T* x, const T* p, const InputSource<T>& in, T* xdot) const {
    const ValveDynamicsParams<T> params{p[0], p[1], p[2], p[3]};
    const ValveDynamicsDerivative<T> d =
        valve_dynamics_derivative(in(0, T(t - params.delay)), x[0], x[1], params, effects_, smoothing_);
    xdot[0] = d.x_dot;
    xdot[1] = d.v_dot;
  }
  template <typename T>
  void outputs(T, const T* x, const T*, const InputSource<T>&, T* y) const {
    y[0] = x[0];
  }
  template <typename T>
  void initial_state(T t0, const T* p, const InputSource<T>& in, T* x) const {
    x[0] = in(0, T(t0 - p[2]));
    x[1] = T(0.0);
  }

 private:
  ValveDynamicsEffects effects_;
  ValveDynamicsSmoothing smoothing_;
};

struct Settings {
  ValveDynamicsEffects effects;
  ValveDynamicsSmoothing smoothing;
  double max_step = 0.0;
};

/// The whole trajectory of one experiment (STYLE §7: a const reference to a long-lived experiment).
class SpoolTrajectoryResidual {
 public:
  SpoolTrajectoryResidual(const Experiment& e, const Settings& settings, double weight_over_sigma,
                          const ScaledParameters* scaling)
      : measured_(&e.require("x", "the valve-dynamics fit")), time_(&e.time), system_(settings.effects, settings.smoothing),
        w_(weight_over_sigma), scaling_(scaling) {
    options_.max_step = settings.max_step;
    table_ = InputTable({"u"}, e.time, {e.require("u", "the valve-dynamics fit")});
    table_.holds = {e.hold_of("u")};
    table_.Finalize();
  }

  template <typename T>
  bool simulate(const T* z, std::vector<T>* x) const {
    T p[kParameters];
    for (int i = 0; i < kParameters; ++i) p[i] = (*scaling_)(z, i);
    Trajectory<T> trajectory;
    const SimulationStatus status = simulate_rk4(system_, p, InputSource<T>(table_), *time_, options_, &trajectory);
    if (!status.ok) return false;
    *x = trajectory.output_signal(0);
    return true;
  }

  template <typename T>
  bool operator()(const T* z, T* residual) const {
    std::vector<T> x;
    if (!simulate(z, &x)) return false;
    for (std::size_t k = 0; k < x.size(); ++k) residual[k] = T(w_) * (T((*measured_)[k]) - x[k]);
    return true;
  }

  static ceres::CostFunction* Create(const Experiment& e, const Settings& settings, double weight_over_sigma,
                                     const ScaledParameters* scaling) {
    return new ceres::AutoDiffCostFunction<SpoolTrajectoryResidual, ceres::DYNAMIC, kParameters>(
        new SpoolTrajectoryResidual(e, settings, weight_over_sigma, scaling), static_cast<int>(e.size()));
  }

 private:
  const std::vector<double>* measured_;
  const std::vector<double>* time_;
  SpoolSystem system_;
  InputTable table_;
  Rk4Options options_;
  double w_;
  const ScaledParameters* scaling_;
};

class ValveDynamicsModel final : public FitModel {
 public:
  ValveDynamicsModel(const ParameterInfo (&table)[4], Settings settings) : settings_(settings) {
    for (int i = 0; i < kParameters; ++i) {
      const bool slew = i == 3;
      table_.push_back(component_parameter("valve", table[i], slew ? settings.effects.slew_rate_limit : true));
    }
  }
  std::string name() const override { return "valve_dynamics"; }
  const std::vector<FitParameter>& parameters() const override { return table_; }
  std::vector<ModelSignal> signals() const override { return {{"x", "1", "normalised spool position"}}; }
  std::vector<std::vector<std::string>> required_inputs(const std::string&) const override { return {{"x"}, {"u"}}; }
  std::vector<std::string> profiled_parameters() const override { return {"valve.delay"}; }
  std::map<std::string, bool> effects() const override {
    return {{"slew_rate_limit", settings_.effects.slew_rate_limit}, {"spool_saturation", settings_.effects.spool_saturation}};
  }
  void add_residuals(const Experiment& e, const SignalSpec& signal, const ScaledParameters& scaling,
                     const ResidualSink& sink) const override {
    sink.add(SpoolTrajectoryResidual::Create(e, settings_, signal.residual_factor(), &scaling));
  }
  SignalComparison compare(const Experiment& e, const SignalSpec&, const std::vector<double>& theta) const override {
    const ScaledParameters unit{std::vector<double>(theta.size(), 1.0)};
    const SpoolTrajectoryResidual r(e, settings_, 1.0, &unit);
    SignalComparison c;
    c.measured = e.require("x", "the valve-dynamics fit");
    if (!r.simulate(theta.data(), &c.predicted)) c.predicted.assign(c.measured.size(), std::nan(""));
    c.input_name = "u";
    c.input = e.require("u", "the valve-dynamics fit");
    return c;
  }

 private:
  Settings settings_;
  std::vector<FitParameter> table_;
};

bool option_bool(const nlohmann::json& options, const std::string& key, bool fallback, const JsonDocument& loc,
                 const std::string& pointer) {
  if (!options.contains(key)) return fallback;
  if (!options[key].is_boolean()) throw loc.error(json_pointer(pointer, key), "expected true or false");
  return options[key].get<bool>();
}

}  // namespace

std::unique_ptr<FitModel> make_valve_dynamics_model(const nlohmann::json& options, const JsonDocument& locator,
                                                    const std::string& options_pointer) {
  const std::vector<std::string> allowed{"table", "slew_rate_limit", "spool_saturation", "max_step"};
  for (const auto& [key, value] : options.items()) {
    (void)value;
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    const std::string near = nearest_name(key, allowed);
    throw locator.error(json_pointer(options_pointer, key),
                        "unknown option \"" + key + "\" of valve_dynamics" +
                            (near.empty() ? "" : " (did you mean \"" + near + "\"?)") +
                            "; expected: table, slew_rate_limit, spool_saturation, max_step");
  }
  std::string table = "report";
  if (options.contains("table")) {
    if (!options["table"].is_string() || (options["table"] != "report" && options["table"] != "paper"))
      throw locator.error(json_pointer(options_pointer, "table"), "expected \"report\" or \"paper\"");
    table = options["table"].get<std::string>();
  }
  Settings s;
  s.effects.slew_rate_limit = option_bool(options, "slew_rate_limit", table == "paper", locator, options_pointer);
  s.effects.spool_saturation = option_bool(options, "spool_saturation", true, locator, options_pointer);
  if (options.contains("max_step")) {
    const auto& m = options["max_step"];
    if (!m.is_number() || !(m.get<double>() >= 0.0))
      throw locator.error(json_pointer(options_pointer, "max_step"), "expected a step >= 0 [s]");
    s.max_step = m.get<double>();
  }
  if (table == "paper") return std::make_unique<ValveDynamicsModel>(kValveDynamicsParameters, s);
  return std::make_unique<ValveDynamicsModel>(kReportValveDynamicsParameters, s);
}

}  // namespace hydroid::fit
