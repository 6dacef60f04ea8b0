#include "ident/fit/valve_flow_fit.h"

#include <cmath>

#include "ident/core/nearest_name.h"
#include "models/valve/directional_valve.h"

namespace hydroid::fit {
namespace {

constexpr int kValveFlowParameters = 8;  // Qn_PA Qn_PB Qn_AT Qn_BT L_PA L_PB L_AT L_BT

template <typename T>
DirectionalValveParams<T> valve_params_from(const T* z, const ScaledParameters& s) {
  T values[kValveFlowParameters];
  for (int i = 0; i < kValveFlowParameters; ++i) values[i] = s(z, i);
  return params_from_block(kDirectionalValveFields<T>, values);
}

/// One sample: measured port flow against directional_valve_flows.
class PortFlowResidual {
 public:
  PortFlowResidual(bool port_a, double x, double p_s, double p_t, double p_a, double p_b, double q,
                   double weight_over_sigma, const ScaledParameters* scaling)
      : port_a_(port_a), x_(x), p_s_(p_s), p_t_(p_t), p_a_(p_a), p_b_(p_b), q_(q), w_(weight_over_sigma),
        scaling_(scaling) {}

  template <typename T>
  T predicted(const T* z) const {
    const DirectionalValveFlows<T> f =
        directional_valve_flows(T(x_), T(p_s_), T(p_t_), T(p_a_), T(p_b_), valve_params_from(z, *scaling_));
    return port_a_ ? f.q_A : f.q_B;
  }
  template <typename T>
  bool operator()(const T* z, T* residual) const {
    residual[0] = T(w_) * (T(q_) - predicted(z));
    return true;
  }
  static ceres::CostFunction* Create(bool port_a, double x, double p_s, double p_t, double p_a, double p_b, double q,
                                     double weight_over_sigma, const ScaledParameters* scaling) {
    return new ceres::AutoDiffCostFunction<PortFlowResidual, 1, kValveFlowParameters>(
        new PortFlowResidual(port_a, x, p_s, p_t, p_a, p_b, q, weight_over_sigma, scaling));
  }

 private:
  bool port_a_;
  double x_, p_s_, p_t_, p_a_, p_b_, q_, w_;
  const ScaledParameters* scaling_;
};

double option_number(const nlohmann::json& options, const std::string& key, double fallback, const JsonDocument& loc,
                     const std::string& pointer) {
  if (!options.contains(key)) return fallback;
  const auto& v = options[key];
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    throw loc.error(json_pointer(pointer, key), "expected a finite number");
  return v.get<double>();
}

void check_option_keys(const nlohmann::json& options, const std::vector<std::string>& allowed, const std::string& model,
                       const JsonDocument& loc, const std::string& pointer) {
  for (const auto& [key, value] : options.items()) {
    (void)value;
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    const std::string near = nearest_name(key, allowed);
    std::string list;
    for (const auto& a : allowed) list += " " + a;
    throw loc.error(json_pointer(pointer, key), "unknown option \"" + key + "\" of " + model +
                                                    (near.empty() ? "" : " (did you mean \"" + near + "\"?)") +
                                                    "; expected:" + list);
  }
}

struct Constants {
  double spool_position = 1.0;
  double tank_pressure = 0.0;
};

std::vector<double> signal_or(const Experiment& e, const std::string& name, double constant) {
  if (const Signal* s = e.bind(name, "the valve flow fits")) return s->values;
  return std::vector<double>(e.size(), constant);
}

class NominalFlowModel final : public FitModel {
 public:
  explicit NominalFlowModel(Constants c) : c_(c) {
    for (int i = 0; i < kValveFlowParameters; ++i)
      table_.push_back(component_parameter("valve", kDirectionalValveParameters[static_cast<std::size_t>(i)], i < 4));
  }
  std::string name() const override { return "nominal_flow"; }
  std::string parameter_set_model() const override { return "directional_valve"; }
  const std::vector<FitParameter>& parameters() const override { return table_; }
  std::vector<ModelSignal> signals() const override {
    return {{"qA", "m^3/s", "flow out of valve port A"}, {"qB", "m^3/s", "flow out of valve port B"}};
  }
  std::vector<std::vector<std::string>> required_inputs(const std::string& signal) const override {
    return {{signal}, {"pS"}, {"pA"}, {"pB"}};
  }
  void add_residuals(const Experiment& e, const SignalSpec& signal, const ScaledParameters& scaling,
                     const ResidualSink& sink) const override {
    const double w = signal.residual_factor();
    const Inputs in = inputs(e, signal.name);
    for (std::size_t k = 0; k < e.size(); ++k)
      sink.add(PortFlowResidual::Create(signal.name == "qA", in.x[k], (*in.p_s)[k], in.p_t[k], (*in.p_a)[k], (*in.p_b)[k],
                                        (*in.q)[k], w, &scaling));
  }
  SignalComparison compare(const Experiment& e, const SignalSpec& signal,
                           const std::vector<double>& theta) const override {
    const Inputs in = inputs(e, signal.name);
    const ScaledParameters unit{std::vector<double>(theta.size(), 1.0)};
    SignalComparison c;
    c.input_name = "pressure drop";
    for (std::size_t k = 0; k < e.size(); ++k) {
      const PortFlowResidual r(signal.name == "qA", in.x[k], (*in.p_s)[k], in.p_t[k], (*in.p_a)[k], (*in.p_b)[k], 0.0, 1.0,
                               &unit);
      c.measured.push_back((*in.q)[k]);
      c.predicted.push_back(r.predicted(theta.data()));
      c.input.push_back(signal.name == "qA" ? (*in.p_s)[k] - (*in.p_a)[k] : (*in.p_s)[k] - (*in.p_b)[k]);
    }
    return c;
  }

 private:
  struct Inputs {
    std::vector<double> x, p_t;
    const std::vector<double>* p_s = nullptr;
    const std::vector<double>* p_a = nullptr;
    const std::vector<double>* p_b = nullptr;
    const std::vector<double>* q = nullptr;
  };
  Inputs inputs(const Experiment& e, const std::string& signal) const {
    Inputs in;
    in.x = signal_or(e, "x", c_.spool_position);
    in.p_t = signal_or(e, "pT", c_.tank_pressure);
    in.p_s = &e.require("pS", "the nominal-flow fit");
    in.p_a = &e.require("pA", "the nominal-flow fit");
    in.p_b = &e.require("pB", "the nominal-flow fit");
    in.q = &e.require(signal, "the nominal-flow fit");
    return in;
  }
  Constants c_;
  std::vector<FitParameter> table_;
};

// ---- opening table -------------------------------------------------------------------------------

struct PathInfo {
  std::string name;
  bool rising;        ///< opens for x > 0
  bool port_a;        ///< measured at port A (else B)
  double sign;        ///< path flow = sign · port flow
  int nominal_index;  ///< row of kDirectionalValveParameters
  const OpeningTable* report_table;
};

PathInfo path_info(const std::string& path) {
  const DirectionalValveTables& t = report_opening_tables();
  if (path == "PA") return {"PA", true, true, 1.0, 0, &t.PA};
  if (path == "PB") return {"PB", false, false, 1.0, 1, &t.PB};
  if (path == "AT") return {"AT", false, true, -1.0, 2, &t.AT};
  return {"BT", true, false, -1.0, 3, &t.BT};
}

/// Opening at x: linear interpolation of o_k = cumulative sums of exp(eta) (see the header).
template <typename T>
T cumulative_opening(const T* z, const ScaledParameters& s, const std::vector<double>& breakpoints, bool rising,
                     double x) {
  using std::exp;
  const int n = static_cast<int>(breakpoints.size());
  // Interval of x (data, not a parameter): clamp to the table's ends.
  int k = 0;
  while (k + 2 < n && x > breakpoints[static_cast<std::size_t>(k + 1)]) ++k;
  const double x0 = breakpoints[static_cast<std::size_t>(k)], x1 = breakpoints[static_cast<std::size_t>(k + 1)];
  const double t = std::clamp((x - x0) / (x1 - x0), 0.0, 1.0);
  // o_k and o_{k+1}; parameters 1..n are eta_0..eta_{n-1} (0 is the nominal flow).
  T o_k(0.0), o_k1(0.0);
  if (rising) {
    for (int i = 0; i <= k; ++i) o_k += exp(s(z, 1 + i));
    o_k1 = o_k + exp(s(z, 1 + k + 1));
  } else {
    for (int i = k + 1; i < n; ++i) o_k1 += exp(s(z, 1 + i));
    o_k = o_k1 + exp(s(z, 1 + k));
  }
  return T(1.0 - t) * o_k + T(t) * o_k1;
}

class PathFlowResidual {
 public:
  PathFlowResidual(const PathInfo* path, const std::vector<double>* breakpoints, double x, double dp, double q,
                   double weight_over_sigma, const ScaledParameters* scaling)
      : path_(path), breakpoints_(breakpoints), x_(x), dp_(dp), q_(q), w_(weight_over_sigma), scaling_(scaling) {}
  template <typename T>
  T predicted(const T* z) const {
    const T opening = cumulative_opening(z, *scaling_, *breakpoints_, path_->rising, x_);
    return valve_path_flow((*scaling_)(z, 0), opening, T(dp_));
  }
  template <typename T>
  bool operator()(T const* const* blocks, T* residual) const {
    residual[0] = T(w_) * (T(q_) - predicted(blocks[0]));
    return true;
  }
  static ceres::CostFunction* Create(const PathInfo* path, const std::vector<double>* breakpoints, double x, double dp,
                                     double q, double weight_over_sigma, const ScaledParameters* scaling) {
    auto* cost = new ceres::DynamicAutoDiffCostFunction<PathFlowResidual, 8>(
        new PathFlowResidual(path, breakpoints, x, dp, q, weight_over_sigma, scaling));
    cost->AddParameterBlock(static_cast<int>(breakpoints->size()) + 1);
    cost->SetNumResiduals(1);
    return cost;
  }

 private:
  const PathInfo* path_;
  const std::vector<double>* breakpoints_;
  double x_, dp_, q_, w_;
  const ScaledParameters* scaling_;
};

class OpeningTableModel final : public FitModel {
 public:
  OpeningTableModel(PathInfo path, std::vector<double> breakpoints, double tank_pressure)
      : path_(std::move(path)), breakpoints_(std::move(breakpoints)), tank_pressure_(tank_pressure) {
    table_.push_back(component_parameter("valve", kDirectionalValveParameters[static_cast<std::size_t>(path_.nominal_index)], false));
    // Start: increments of the report's table at these breakpoints (floor 1e-6 for flat parts).
    const std::size_t n = breakpoints_.size();
    std::vector<double> o(n);
    for (std::size_t k = 0; k < n; ++k) o[k] = (*path_.report_table)(breakpoints_[k]);
    for (std::size_t k = 0; k < n; ++k) {
      double increment;
      if (path_.rising)
        increment = k == 0 ? o[0] : o[k] - o[k - 1];
      else
        increment = k + 1 == n ? o[n - 1] : o[k] - o[k + 1];
      const double eta = std::log(std::max(increment, 1e-6));
      table_.push_back({table_prefix() + "log_increment_" + std::to_string(k), "eta_" + std::to_string(k), "-", eta, -25.0, 2.0, 1.0,
                        "log of the opening increment at breakpoint x = " + std::to_string(breakpoints_[k]), true});
    }
  }
  std::string name() const override { return "opening_table"; }
  std::string parameter_set_model() const override { return "opening_table_" + path_.name; }
  /// The table's component name: "opening_PA." etc.
  std::string table_prefix() const { return "opening_" + path_.name + "."; }
  const std::vector<FitParameter>& parameters() const override { return table_; }
  std::vector<ModelSignal> signals() const override {
    return {{"path_flow", "m^3/s", "flow through path " + path_.name}};
  }
  std::vector<std::vector<std::string>> required_inputs(const std::string&) const override {
    return {{"x"}, {path_.port_a ? "qA" : "qB"}, {pressure_names().first}, {pressure_names().second}};
  }
  void add_residuals(const Experiment& e, const SignalSpec& signal, const ScaledParameters& scaling,
                     const ResidualSink& sink) const override {
    const double w = signal.residual_factor();
    const Inputs in = inputs(e);
    for (std::size_t k = 0; k < e.size(); ++k)
      sink.add(PathFlowResidual::Create(&path_, &breakpoints_, (*in.x)[k], in.dp[k], in.q[k], w, &scaling));
  }
  SignalComparison compare(const Experiment& e, const SignalSpec&, const std::vector<double>& theta) const override {
    const Inputs in = inputs(e);
    const ScaledParameters unit{std::vector<double>(theta.size(), 1.0)};
    SignalComparison c;
    c.input_name = "x";
    c.input = *in.x;
    for (std::size_t k = 0; k < e.size(); ++k) {
      const PathFlowResidual r(&path_, &breakpoints_, (*in.x)[k], in.dp[k], 0.0, 1.0, &unit);
      c.measured.push_back(in.q[k]);
      c.predicted.push_back(r.predicted(theta.data()));
    }
    return c;
  }
  std::vector<Derived> derived(const std::vector<double>& theta) const override {
    std::vector<Derived> out;
    const std::vector<double> o = openings(theta);
    for (std::size_t k = 0; k < o.size(); ++k) {
      out.push_back({table_prefix() + "spool_" + std::to_string(k), breakpoints_[k], "-", "breakpoint " + std::to_string(k) + " of the table"});
      out.push_back({table_prefix() + "opening_" + std::to_string(k), o[k], "-", "relative opening at breakpoint " + std::to_string(k)});
    }
    return out;
  }
  /// Table values o_k at SI parameters theta.
  std::vector<double> openings(const std::vector<double>& theta) const {
    const ScaledParameters unit{std::vector<double>(theta.size(), 1.0)};
    std::vector<double> o;
    for (const double x : breakpoints_) o.push_back(cumulative_opening(theta.data(), unit, breakpoints_, path_.rising, x));
    return o;
  }

 private:
  std::pair<std::string, std::string> pressure_names() const {
    if (path_.name == "PA") return {"pS", "pA"};
    if (path_.name == "PB") return {"pS", "pB"};
    if (path_.name == "AT") return {"pA", "pT"};
    return {"pB", "pT"};
  }
  struct Inputs {
    const std::vector<double>* x = nullptr;
    std::vector<double> dp, q;
  };
  Inputs inputs(const Experiment& e) const {
    Inputs in;
    in.x = &e.require("x", "the opening-table fit");
    const auto [hi, lo] = pressure_names();
    const std::vector<double> p_hi = hi == "pT" ? signal_or(e, "pT", tank_pressure_) : e.require(hi, "the opening-table fit");
    const std::vector<double> p_lo = lo == "pT" ? signal_or(e, "pT", tank_pressure_) : e.require(lo, "the opening-table fit");
    const std::vector<double>& q = e.require(path_.port_a ? "qA" : "qB", "the opening-table fit");
    for (std::size_t k = 0; k < e.size(); ++k) {
      in.dp.push_back(p_hi[k] - p_lo[k]);
      in.q.push_back(path_.sign * q[k]);
    }
    return in;
  }
  PathInfo path_;
  std::vector<double> breakpoints_;
  double tank_pressure_;
  std::vector<FitParameter> table_;
};

}  // namespace

std::unique_ptr<FitModel> make_nominal_flow_model(const nlohmann::json& options, const JsonDocument& locator,
                                                  const std::string& options_pointer) {
  check_option_keys(options, {"spool_position", "tank_pressure"}, "nominal_flow", locator, options_pointer);
  Constants c;
  c.spool_position = option_number(options, "spool_position", 1.0, locator, options_pointer);
  c.tank_pressure = option_number(options, "tank_pressure", 0.0, locator, options_pointer);
  if (std::abs(c.spool_position) > 1.0)
    throw locator.error(json_pointer(options_pointer, "spool_position"), "expected a spool position in [-1, 1]");
  return std::make_unique<NominalFlowModel>(c);
}

std::unique_ptr<FitModel> make_opening_table_model(const nlohmann::json& options, const JsonDocument& locator,
                                                   const std::string& options_pointer) {
  check_option_keys(options, {"path", "breakpoints", "tank_pressure"}, "opening_table", locator, options_pointer);
  if (!options.contains("path") || !options["path"].is_string())
    throw locator.error(json_pointer(options_pointer, "path"), "expected \"path\": one of \"PA\", \"PB\", \"AT\", \"BT\"");
  const std::string path = options["path"].get<std::string>();
  if (path != "PA" && path != "PB" && path != "AT" && path != "BT")
    throw locator.error(json_pointer(options_pointer, "path"), "unknown path \"" + path + "\"; expected PA, PB, AT or BT");
  const PathInfo info = path_info(path);
  std::vector<double> breakpoints = info.report_table->spool();
  if (options.contains("breakpoints")) {
    const std::string p = json_pointer(options_pointer, "breakpoints");
    const auto& b = options["breakpoints"];
    if (!b.is_array() || b.size() < 2) throw locator.error(p, "expected an array of at least 2 spool positions");
    breakpoints.clear();
    for (std::size_t k = 0; k < b.size(); ++k) {
      if (!b[k].is_number()) throw locator.error(json_pointer(p, k), "expected a number");
      breakpoints.push_back(b[k].get<double>());
      if (k > 0 && !(breakpoints[k] > breakpoints[k - 1]))
        throw locator.error(json_pointer(p, k), "breakpoints must be strictly increasing");
    }
  }
  return std::make_unique<OpeningTableModel>(info, breakpoints,
                                             option_number(options, "tank_pressure", 0.0, locator, options_pointer));
}

}  // namespace hydroid::fit
