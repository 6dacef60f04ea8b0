#include "ident/fit/chamber_pressure_fit.h"

#include "ident/core/nearest_name.h"
#include "models/cylinder/differential_cylinder.h"
#include "models/cylinder/symmetric_cylinder.h"
#include "models/system/declaration.h"
#include "models/system/input_source.h"
#include "models/system/rk4.h"
#include "models/system/trajectory.h"
#include "models/valve/directional_valve.h"

namespace hydroid::fit {
namespace {

enum class Cylinder { kSymmetric, kDifferential };
enum class Flows { kClosed, kMeasured, kValve };

constexpr int kSymmetricRows = static_cast<int>(kSymmetricCylinderFields<double>.size());
constexpr int kDifferentialRows = static_cast<int>(kDifferentialCylinderFields<double>.size());
constexpr int kValveRows = static_cast<int>(kDirectionalValveFields<double>.size());

// Input columns of the simulation.
enum Input : std::size_t { kY, kV, kQA, kQB, kX, kPS, kPT, kInputs };

struct Layout {
  Cylinder cylinder;
  Flows flows;
  int cylinder_rows() const { return cylinder == Cylinder::kSymmetric ? kSymmetricRows : kDifferentialRows; }
  int valve_offset() const { return cylinder_rows(); }
  int initial_offset() const { return cylinder_rows() + (flows == Flows::kValve ? kValveRows : 0); }
  int size() const { return initial_offset() + 2; }
};

/// Chamber pressures as a system of models/system/system.h (states pA, pB).
class ChamberSystem {
 public:
  static const SystemDeclaration& declaration() {
    static const SystemDeclaration d = [] {
      SystemDeclaration d;
      d.name = "chamber_pressure";
      d.description = "cylinder chamber pressures driven by piston motion and chamber flows";
      d.states = {{"pA", "Pa", 1e7, "pressure, chamber A / side 1"}, {"pB", "Pa", 1e7, "pressure, chamber B / side 2"}};
      d.inputs = {{"y", "m", ""}, {"v", "m/s", ""}, {"qA", "m^3/s", ""}, {"qB", "m^3/s", ""},
                  {"x", "1", ""},  {"pS", "Pa", ""},  {"pT", "Pa", ""}};
      d.outputs = {{"pA", "Pa", ""}, {"pB", "Pa", ""}};
      return d;
    }();
    return d;
  }
  explicit ChamberSystem(Layout layout) : layout_(layout) {}

  template <typename T>
  void derivatives(T t, const T* s, const T* p, const InputSource<T>& in, T* sdot) const {
    const T y = in(kY, t), v = in(kV, t);
    T q_a = T(0.0), q_b = T(0.0);
    if (layout_.flows == Flows::kMeasured) {
      q_a = in(kQA, t);
      q_b = in(kQB, t);
    } else if (layout_.flows == Flows::kValve) {
      const DirectionalValveParams<T> valve = params_from_block(kDirectionalValveFields<T>, p + layout_.valve_offset());
      const DirectionalValveFlows<T> f = directional_valve_flows(in(kX, t), in(kPS, t), in(kPT, t), s[0], s[1], valve);
      q_a = f.q_A;
      q_b = f.q_B;
    }
    if (layout_.cylinder == Cylinder::kSymmetric) {
      const SymmetricCylinderParams<T> c = params_from_block(kSymmetricCylinderFields<T>, p);
      // Paper notation: q1 flows INTO side 1, q2 flows OUT of side 2 (q2 = -qB).
      const std::array<T, 2> d = cylinder_pressure_derivatives(q_a, T(-q_b), y, v, s[0], s[1], c);
      sdot[0] = d[0];
      sdot[1] = d[1];
    } else {
      const DifferentialCylinderParams<T> c = params_from_block(kDifferentialCylinderFields<T>, p);
      const ChamberPressureRates<T> d = chamber_pressure_rates(y, v, s[0], s[1], q_a, q_b, c);
      sdot[0] = d.dp_A;
      sdot[1] = d.dp_B;
    }
  }
  template <typename T>
  void outputs(T, const T* s, const T*, const InputSource<T>&, T* out) const {
    out[0] = s[0];
    out[1] = s[1];
  }
  template <typename T>
  void initial_state(T, const T* p, const InputSource<T>&, T* s) const {
    s[0] = p[layout_.initial_offset()];
    s[1] = p[layout_.initial_offset() + 1];
  }

 private:
  Layout layout_;
};

struct Settings {
  Layout layout;
  double max_step = 0.0;
  double tank_pressure = 0.0;
};

InputTable input_table(const Experiment& e, const Settings& s) {
  auto column = [&](const std::string& name, bool needed, double constant) -> std::vector<double> {
    if (const Signal* sig = e.bind(name, "the chamber-pressure fit")) return sig->values;
    if (needed) return e.require(name, "the chamber-pressure fit");
    return {constant};
  };
  const bool valve = s.layout.flows == Flows::kValve, measured = s.layout.flows == Flows::kMeasured;
  InputTable t({"y", "v", "qA", "qB", "x", "pS", "pT"}, e.time,
               {column("y", true, 0.0), e.bind("v", "the chamber-pressure fit") ? e.find("v")->values : differentiate(e.time, e.require("y", "the chamber-pressure fit")),
                column("qA", measured, 0.0), column("qB", measured, 0.0), column("x", valve, 0.0),
                column("pS", valve, 0.0), column("pT", false, s.tank_pressure)});
  t.Finalize();
  return t;
}

template <int N>
class ChamberPressureResidual {
 public:
  ChamberPressureResidual(const Experiment& e, int output, const Settings& settings, double weight_over_sigma,
                          const ScaledParameters* scaling)
      : measured_(&e.require(output == 0 ? "pA" : "pB", "the chamber-pressure fit")), time_(&e.time),
        output_(output), system_(settings.layout), table_(input_table(e, settings)), w_(weight_over_sigma),
        scaling_(scaling) {
    options_.max_step = settings.max_step;
  }

  template <typename T>
  bool simulate(const T* z, std::vector<T>* p_out) const {
    T p[N];
    for (int i = 0; i < N; ++i) p[i] = (*scaling_)(z, i);
    Trajectory<T> trajectory;
    if (!simulate_rk4(system_, p, InputSource<T>(table_), *time_, options_, &trajectory).ok) return false;
    *p_out = trajectory.output_signal(static_cast<std::size_t>(output_));
    return true;
  }
  template <typename T>
  bool operator()(const T* z, T* residual) const {
    std::vector<T> p;
    if (!simulate(z, &p)) return false;
    for (std::size_t k = 0; k < p.size(); ++k) residual[k] = T(w_) * (T((*measured_)[k]) - p[k]);
    return true;
  }
  static ceres::CostFunction* Create(const Experiment& e, int output, const Settings& settings, double w,
                                     const ScaledParameters* scaling) {
    return new ceres::AutoDiffCostFunction<ChamberPressureResidual, ceres::DYNAMIC, N>(
        new ChamberPressureResidual(e, output, settings, w, scaling), static_cast<int>(e.size()));
  }

 private:
  const std::vector<double>* measured_;
  const std::vector<double>* time_;
  int output_;
  ChamberSystem system_;
  InputTable table_;
  Rk4Options options_;
  double w_;
  const ScaledParameters* scaling_;
};

/// Dispatch on the block size (fixed-size Jets: one simulation gives every derivative).
template <typename F>
auto with_size(const Layout& layout, F&& f) {
  const int n = layout.size();
  if (n == kSymmetricRows + 2) return f(std::integral_constant<int, kSymmetricRows + 2>{});
  if (n == kDifferentialRows + 2) return f(std::integral_constant<int, kDifferentialRows + 2>{});
  if (n == kSymmetricRows + kValveRows + 2) return f(std::integral_constant<int, kSymmetricRows + kValveRows + 2>{});
  return f(std::integral_constant<int, kDifferentialRows + kValveRows + 2>{});
}

class ChamberPressureModel final : public FitModel {
 public:
  explicit ChamberPressureModel(Settings settings) : settings_(settings) {
    if (settings.layout.cylinder == Cylinder::kSymmetric) {
      for (const auto& row : kSymmetricCylinderParameters) {
        const std::string n = row.name;
        table_.push_back(component_parameter("cylinder", row, n == "bulk_modulus" || n == "leakage_coefficient" || n == "bleed_coefficient"));
      }
    } else {
      for (const auto& row : kDifferentialCylinderParameters) {
        const std::string n = row.name;
        table_.push_back(component_parameter("cylinder", row, n == "bulk_modulus" || n == "internal_leakage"));
      }
    }
    if (settings.layout.flows == Flows::kValve)
      for (int i = 0; i < kValveRows; ++i)  // the nominal flows fixed, the null leakages free
        table_.push_back(component_parameter("valve", kDirectionalValveParameters[i], i >= 4));
    table_.push_back({"cylinder.initial_pA", "p_A0", "Pa", 1e7, -1e6, 5e7, 1e6, "pressure in chamber A at the first sample", true});
    table_.push_back({"cylinder.initial_pB", "p_B0", "Pa", 1e7, -1e6, 5e7, 1e6, "pressure in chamber B at the first sample", true});
  }
  std::string name() const override { return "chamber_pressure"; }
  std::string parameter_set_model() const override {
    return settings_.layout.cylinder == Cylinder::kSymmetric ? "symmetric_cylinder" : "differential_cylinder";
  }
  const std::vector<FitParameter>& parameters() const override { return table_; }
  std::vector<ModelSignal> signals() const override {
    return {{"pA", "Pa", "pressure, chamber A / side 1"}, {"pB", "Pa", "pressure, chamber B / side 2"}};
  }
  std::vector<std::vector<std::string>> required_inputs(const std::string& signal) const override {
    std::vector<std::vector<std::string>> r{{signal}, {"y"}};
    if (settings_.layout.flows == Flows::kMeasured) r.push_back({"qA+qB"});
    if (settings_.layout.flows == Flows::kValve) r.push_back({"x+pS"});
    return r;
  }
  void add_residuals(const Experiment& e, const SignalSpec& signal, const ScaledParameters& scaling,
                     const ResidualSink& sink) const override {
    const double w = signal.residual_factor();
    const int output = signal.name == "pA" ? 0 : 1;
    sink.add(with_size(settings_.layout, [&](auto n) {
      return ChamberPressureResidual<decltype(n)::value>::Create(e, output, settings_, w, &scaling);
    }));
  }
  SignalComparison compare(const Experiment& e, const SignalSpec& signal,
                           const std::vector<double>& theta) const override {
    const ScaledParameters unit{std::vector<double>(theta.size(), 1.0)};
    const int output = signal.name == "pA" ? 0 : 1;
    SignalComparison c;
    c.measured = e.require(signal.name, "the chamber-pressure fit");
    const bool ok = with_size(settings_.layout, [&](auto n) {
      const ChamberPressureResidual<decltype(n)::value> r(e, output, settings_, 1.0, &unit);
      return r.simulate(theta.data(), &c.predicted);
    });
    if (!ok) c.predicted.assign(c.measured.size(), std::nan(""));
    c.input_name = "y";
    c.input = e.require("y", "the chamber-pressure fit");
    return c;
  }

 private:
  Settings settings_;
  std::vector<FitParameter> table_;
};

}  // namespace

std::unique_ptr<FitModel> make_chamber_pressure_model(const nlohmann::json& options, const JsonDocument& locator,
                                                      const std::string& options_pointer) {
  Settings s{{Cylinder::kSymmetric, Flows::kClosed}, 0.0, 0.0};
  const std::vector<std::string> allowed{"cylinder", "flows", "max_step", "tank_pressure"};
  for (const auto& [key, value] : options.items()) {
    const std::string p = json_pointer(options_pointer, key);
    if (key == "cylinder") {
      if (value == "symmetric")
        s.layout.cylinder = Cylinder::kSymmetric;
      else if (value == "differential")
        s.layout.cylinder = Cylinder::kDifferential;
      else
        throw locator.error(p, "expected \"symmetric\" or \"differential\"");
    } else if (key == "flows") {
      if (value == "closed")
        s.layout.flows = Flows::kClosed;
      else if (value == "measured")
        s.layout.flows = Flows::kMeasured;
      else if (value == "valve")
        s.layout.flows = Flows::kValve;
      else
        throw locator.error(p, "expected \"closed\", \"measured\" or \"valve\"");
    } else if (key == "max_step" || key == "tank_pressure") {
      if (!value.is_number() || !std::isfinite(value.get<double>()) || (key == "max_step" && value.get<double>() < 0.0))
        throw locator.error(p, key == "max_step" ? "expected a step >= 0 [s]" : "expected a pressure [Pa]");
      (key == "max_step" ? s.max_step : s.tank_pressure) = value.get<double>();
    } else {
      const std::string near = nearest_name(key, allowed);
      throw locator.error(p, "unknown option \"" + key + "\" of chamber_pressure" +
                                 (near.empty() ? "" : " (did you mean \"" + near + "\"?)") +
                                 "; expected: cylinder, flows, max_step, tank_pressure");
    }
  }
  return std::make_unique<ChamberPressureModel>(s);
}

}  // namespace hydroid::fit
