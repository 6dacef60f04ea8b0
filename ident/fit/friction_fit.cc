#include "ident/fit/friction_fit.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "ident/core/nearest_name.h"
#include "models/cylinder/differential_cylinder.h"
#include "models/friction/friction.h"

namespace hydroid::fit {
namespace {

// Block layout. Per branch: Fs Fc vs b (Stribeck map) or Fc b (stribeck off); then m F0 A_A A_B.
//   symmetric 8 / 6, asymmetric 12 / 8 entries.
// F_h = hydraulic_force(pA, pB) of models/cylinder/differential_cylinder.h when F is not recorded.
template <bool kAsymmetric, bool kStribeck>
struct FrictionLayout {
  static constexpr int kCoefficients = kStribeck ? 4 : 2;
  static constexpr int kBranches = kAsymmetric ? 2 : 1;
  static constexpr int kMass = kCoefficients * kBranches;
  static constexpr int kOffset = kMass + 1;
  static constexpr int kAreaA = kMass + 2;
  static constexpr int kAreaB = kMass + 3;
  static constexpr int kSize = kMass + 4;
};

/// Rows of kFrictionParameters in a branch: all four, or coulomb_force and viscous_coefficient.
template <bool kStribeck>
constexpr std::array<int, kStribeck ? 4 : 2> kBranchRows() {
  if constexpr (kStribeck)
    return {0, 1, 2, 3};
  else
    return {1, 3};
}

/// Friction coefficients of one branch from the block (offset `first`). Without the Stribeck term
/// F_s = F_c, so g(v) = F_c for any v_s (kept at 1 m/s, unused): F_f = F_c s(v) + b v.
template <bool kStribeck, typename T>
FrictionParams<T> branch_params(const T* z, const ScaledParameters& s, int first) {
  if constexpr (kStribeck) {
    const T c[4] = {s(z, first), s(z, first + 1), s(z, first + 2), s(z, first + 3)};
    return params_from_block(kFrictionFields<T>, c);
  } else {
    const T c[4] = {s(z, first), s(z, first), T(1.0), s(z, first + 1)};
    return params_from_block(kFrictionFields<T>, c);
  }
}

/// One sample of the force balance (STYLE §7: built from one observation).
template <bool kAsymmetric, bool kStribeck>
class FrictionForceBalanceResidual {
 public:
  using Layout = FrictionLayout<kAsymmetric, kStribeck>;

  /// One observation: `force` is F_h when `has_force`, else pressures p_a, p_b are used with the
  /// areas of the block.
  struct Sample {
    double v, a;
    bool has_force;
    double force, p_a, p_b, load, weight_over_sigma;
    const ScaledParameters* scaling;
    double regularisation_velocity;
  };

  explicit FrictionForceBalanceResidual(const Sample& sample) : x_(sample) {}

  template <typename T>
  bool operator()(const T* z, T* residual) const {
    residual[0] = T(x_.weight_over_sigma) * (measured_friction(z) - predicted_friction(z));
    return true;
  }

  /// F_h: the recorded actuator force, or pA A_A - pB A_B.
  template <typename T>
  T actuator_force(const T* z) const {
    if (x_.has_force) return T(x_.force);
    const ScaledParameters& s = *x_.scaling;
    DifferentialCylinderParams<T> cylinder{};
    cylinder.area_A = s(z, Layout::kAreaA);
    cylinder.area_B = s(z, Layout::kAreaB);
    return hydraulic_force(T(x_.p_a), T(x_.p_b), cylinder);
  }

  template <typename T>
  T measured_friction(const T* z) const {
    const ScaledParameters& s = *x_.scaling;
    return actuator_force(z) - s(z, Layout::kMass) * T(x_.a) - T(x_.load) - s(z, Layout::kOffset);
  }

  template <typename T>
  T predicted_friction(const T* z) const {
    const ScaledParameters& s = *x_.scaling;
    const T v(x_.v);
    const FrictionSmoothing smoothing{x_.regularisation_velocity};
    const FrictionParams<T> positive = branch_params<kStribeck>(z, s, 0);
    if constexpr (kAsymmetric) {
      const AsymmetricFrictionParams<T> p{positive, branch_params<kStribeck>(z, s, Layout::kCoefficients)};
      return friction_force(v, p, smoothing);
    } else {
      return friction_force(v, positive, smoothing);
    }
  }

  static ceres::CostFunction* Create(const Sample& sample) {
    return new ceres::AutoDiffCostFunction<FrictionForceBalanceResidual, 1, Layout::kSize>(
        new FrictionForceBalanceResidual(sample));
  }

 private:
  Sample x_;
};

template <bool kAsymmetric, bool kStribeck>
class FrictionForceBalanceModel final : public FitModel {
 public:
  using Layout = FrictionLayout<kAsymmetric, kStribeck>;
  using Residual = FrictionForceBalanceResidual<kAsymmetric, kStribeck>;

  /// `regularisation_velocity` <= 0: chosen from the estimation data (adapt_to_data).
  FrictionForceBalanceModel(double regularisation_velocity, double minimum_speed)
      : eps_(regularisation_velocity), eps_given_(regularisation_velocity > 0.0), minimum_speed_(minimum_speed) {
    const char* suffix[2] = {"_positive", "_negative"};
    for (int b = 0; b < Layout::kBranches; ++b)
      for (const int i : kBranchRows<kStribeck>()) {
        const ParameterInfo& info = kFrictionParameters[static_cast<std::size_t>(i)];
        table_.push_back(component_parameter("friction", info, true, kAsymmetric ? std::string(info.name) + suffix[b] : ""));
      }
    // Force-balance terms (not friction physics): these rows belong to this fit.
    table_.push_back({"load.moving_mass", "m", "kg", 0.0, 0.0, 1.0e5, 100.0,
                      "moving mass reduced to the piston (fixed 0 = neglected)", false});
    table_.push_back({"load.force_offset", "F_0", "N", 0.0, -1.0e5, 1.0e5, 1.0e3,
                      "constant force: sensor offset or constant load", false});
    // Piston areas from the cylinder's table (used only when F is computed from pA, pB).
    table_.push_back(component_parameter("cylinder", kDifferentialCylinderParameters[0], false));
    table_.push_back(component_parameter("cylinder", kDifferentialCylinderParameters[1], false));
  }

  std::string name() const override { return "friction_force_balance"; }
  std::string parameter_set_model() const override { return "friction"; }
  std::map<std::string, bool> effects() const override {
    return {{"asymmetric_friction", kAsymmetric}, {"stribeck_friction", kStribeck}};
  }
  const std::vector<FitParameter>& parameters() const override { return table_; }
  std::vector<ModelSignal> signals() const override {
    return {{"friction_force", "N", "F_h - m a - F_load - F_0 against the friction map F_f(v)"}};
  }
  std::vector<std::vector<std::string>> required_inputs(const std::string&) const override {
    return {{"v"}, {"F", "pA+pB"}};
  }

  std::string unknown_parameter_hint(const std::string& name) const override {
    if (kStribeck) return "";
    for (const int i : {0, 2}) {
      const std::string row = std::string("friction.") + kFrictionParameters[static_cast<std::size_t>(i)].name;
      if (name.rfind(row, 0) == 0)
        return "; \"" + name + "\" belongs to the Stribeck term, which \"stribeck\": false (/options/stribeck) removes";
    }
    return "";
  }

  // Data-driven smoothing width of sign(v) (unless configured): a fixed 1 mm/s biases F_c and b by
  // ~1.4 % on a drive whose speeds are a few cm/s, since s(v) = v/sqrt(v^2 + eps^2) falls short of
  // sign(v) by 0.5 (eps/v)^2 for |v| >> eps; eps = 1e-3 max|v| keeps that below 0.5 % down to
  // |v| = 1 % of the top speed. Floor: a velocity of 1 um/s, below any encoder's resolution.
  void adapt_to_data(const std::vector<Experiment>& estimation, std::vector<std::string>* notes) override {
    if (eps_given_) return;
    double top = 0.0;
    for (const auto& e : estimation)
      if (const Signal* v = e.find("v"))
        for (const double x : v->values) top = std::max(top, std::abs(x));
    eps_ = std::max(kRegularisationFraction * top, kRegularisationFloor);
    notes->push_back(fmt::format("regularisation_velocity = {:.4g} m/s (default: {:g} of the largest |v| = {:.4g} m/s "
                                 "of the estimation data, at least {:g} m/s)",
                                 eps_, kRegularisationFraction, top, kRegularisationFloor));
  }

  nlohmann::json resolved_options() const override {
    return {{"variant", kAsymmetric ? "asymmetric" : "symmetric"},
            {"stribeck", kStribeck},
            {"regularisation_velocity", eps_},
            {"regularisation_velocity_source", eps_given_ ? "configured" : "data"},
            {"minimum_speed", minimum_speed_}};
  }

  void add_residuals(const Experiment& e, const SignalSpec& signal, const ScaledParameters& scaling,
                     const ResidualSink& sink) const override {
    const double w = signal.residual_factor();
    const Inputs in = inputs(e);
    for (std::size_t k = 0; k < e.size(); ++k)
      if (used(in, k)) sink.add(Residual::Create(sample(in, k, w, &scaling)));
  }

  SignalComparison compare(const Experiment& e, const SignalSpec&, const std::vector<double>& theta) const override {
    const Inputs in = inputs(e);
    const ScaledParameters unit{std::vector<double>(theta.size(), 1.0)};
    SignalComparison c;
    c.input_name = "v";
    // The benchmark's relative error ||tau - tau_hat|| / ||tau||: tau the measured force F_h, tau_hat =
    // m a + F_f(v) + F_load + F_0, so tau - tau_hat is the friction residual itself.
    c.reference_name = "F_h";
    for (std::size_t k = 0; k < e.size(); ++k) {
      if (!used(in, k)) continue;
      const Residual r(sample(in, k, 1.0, &unit));
      c.input.push_back((*in.v)[k]);
      c.measured.push_back(r.measured_friction(theta.data()));
      c.predicted.push_back(r.predicted_friction(theta.data()));
      c.reference.push_back(r.actuator_force(theta.data()));
    }
    return c;
  }

 private:
  static constexpr double kRegularisationFraction = 1e-3;  ///< of the largest |v| [-]
  static constexpr double kRegularisationFloor = 1e-6;     ///< [m/s]

  struct Inputs {
    const std::vector<double>* v = nullptr;
    std::vector<double> a;
    const std::vector<double>* force = nullptr;
    const std::vector<double>* p_a = nullptr;
    const std::vector<double>* p_b = nullptr;
    const std::vector<double>* load = nullptr;
  };
  Inputs inputs(const Experiment& e) const {
    Inputs in;
    in.v = &e.require("v", "the friction force balance");
    const Signal* a = e.bind("a", "the friction force balance");
    in.a = a ? a->values : differentiate(e.time, *in.v);
    if (const Signal* f = e.bind("F", "the friction force balance")) {
      in.force = &f->values;
    } else {
      in.p_a = &e.require("pA", "the friction force balance (no actuator force F recorded)");
      in.p_b = &e.require("pB", "the friction force balance (no actuator force F recorded)");
    }
    if (const Signal* load = e.find("F_load")) in.load = &load->values;
    return in;
  }
  /// Samples below minimum_speed are left out (standstill: the friction there is any force up to
  /// the breakaway level, which no map of v describes).
  bool used(const Inputs& in, std::size_t k) const { return std::abs((*in.v)[k]) >= minimum_speed_; }
  typename Residual::Sample sample(const Inputs& in, std::size_t k, double w, const ScaledParameters* scaling) const {
    return {(*in.v)[k], in.a[k], in.force != nullptr, in.force ? (*in.force)[k] : 0.0, in.p_a ? (*in.p_a)[k] : 0.0,
            in.p_b ? (*in.p_b)[k] : 0.0, in.load ? (*in.load)[k] : 0.0, w, scaling, eps_};
  }

  double eps_;
  bool eps_given_;
  double minimum_speed_;
  std::vector<FitParameter> table_;
};

template <bool kAsymmetric>
std::unique_ptr<FitModel> make_variant(bool stribeck, double eps, double minimum_speed) {
  if (stribeck) return std::make_unique<FrictionForceBalanceModel<kAsymmetric, true>>(eps, minimum_speed);
  return std::make_unique<FrictionForceBalanceModel<kAsymmetric, false>>(eps, minimum_speed);
}

}  // namespace

std::unique_ptr<FitModel> make_friction_force_balance(const nlohmann::json& options, const JsonDocument& locator,
                                                      const std::string& options_pointer) {
  const std::vector<std::string> known{"variant", "stribeck", "regularisation_velocity", "minimum_speed"};
  std::string variant = "symmetric";
  bool stribeck = true;
  double eps = 0.0;  // from the data
  double minimum_speed = 0.0;
  for (const auto& [key, value] : options.items()) {
    const std::string p = json_pointer(options_pointer, key);
    if (key == "variant") {
      if (!value.is_string() || (value != "symmetric" && value != "asymmetric"))
        throw locator.error(p, "expected \"symmetric\" or \"asymmetric\"");
      variant = value.get<std::string>();
    } else if (key == "stribeck") {
      if (!value.is_boolean())
        throw locator.error(p, "expected true (Stribeck map) or false (F_f = F_c sign(v) + b v: no static_force, "
                               "stribeck_velocity)");
      stribeck = value.get<bool>();
    } else if (key == "regularisation_velocity") {
      if (!value.is_number() || !(value.get<double>() > 0.0))
        throw locator.error(p, "expected a velocity > 0 [m/s] (smooth-sign width of the friction map; omit it for "
                               "the data-driven default)");
      eps = value.get<double>();
    } else if (key == "minimum_speed") {
      if (!value.is_number() || !(value.get<double>() >= 0.0))
        throw locator.error(p, "expected a speed >= 0 [m/s] (samples with |v| below it are left out)");
      minimum_speed = value.get<double>();
    } else {
      const std::string near = nearest_name(key, known);
      throw locator.error(p, "unknown option \"" + key + "\"" + (near.empty() ? "" : " (did you mean \"" + near + "\"?)") +
                                 " of friction_force_balance; expected variant, stribeck, regularisation_velocity, "
                                 "minimum_speed");
    }
  }
  if (variant == "asymmetric") return make_variant<true>(stribeck, eps, minimum_speed);
  return make_variant<false>(stribeck, eps, minimum_speed);
}

}  // namespace hydroid::fit
