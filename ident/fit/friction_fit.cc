#include "ident/fit/friction_fit.h"

#include "models/cylinder/differential_cylinder.h"
#include "models/friction/friction.h"

namespace hydroid::fit {
namespace {

// Block layout. Symmetric:  Fs Fc vs b | m F0 A_A A_B             (8)
//               Asymmetric: Fs+ Fc+ vs+ b+ Fs- Fc- vs- b- | m F0 A_A A_B   (12)
// F_h = hydraulic_force(pA, pB) of models/cylinder/differential_cylinder.h when F is not recorded.
constexpr int kFrictionCoefficients = 4;

template <bool kAsymmetric>
struct FrictionLayout {
  static constexpr int kBranches = kAsymmetric ? 2 : 1;
  static constexpr int kMass = kFrictionCoefficients * kBranches;
  static constexpr int kOffset = kMass + 1;
  static constexpr int kAreaA = kMass + 2;
  static constexpr int kAreaB = kMass + 3;
  static constexpr int kSize = kMass + 4;
};

/// One sample of the force balance (STYLE §7: built from one observation).
template <bool kAsymmetric>
class FrictionForceBalanceResidual {
 public:
  using Layout = FrictionLayout<kAsymmetric>;

  /// `force` is F_h when `has_force`, else pressures pA, pB are used with the areas of the block.
  FrictionForceBalanceResidual(double v, double a, bool has_force, double force, double p_a, double p_b,
                               double load, double weight_over_sigma, const ScaledParameters* scaling,
                               double regularisation_velocity)
      : v_(v), a_(a), has_force_(has_force), force_(force), p_a_(p_a), p_b_(p_b), load_(load),
        w_(weight_over_sigma), scaling_(scaling), eps_(regularisation_velocity) {}

  template <typename T>
  bool operator()(const T* z, T* residual) const {
    residual[0] = T(w_) * (measured_friction(z) - predicted_friction(z));
    return true;
  }

  template <typename T>
  T measured_friction(const T* z) const {
    const ScaledParameters& s = *scaling_;
    T hydraulic = T(force_);
    if (!has_force_) {
      DifferentialCylinderParams<T> cylinder{};
      cylinder.area_A = s(z, Layout::kAreaA);
      cylinder.area_B = s(z, Layout::kAreaB);
      hydraulic = hydraulic_force(T(p_a_), T(p_b_), cylinder);
    }
    return hydraulic - s(z, Layout::kMass) * T(a_) - T(load_) - s(z, Layout::kOffset);
  }

  template <typename T>
  T predicted_friction(const T* z) const {
    const ScaledParameters& s = *scaling_;
    const T coefficients[kFrictionCoefficients] = {s(z, 0), s(z, 1), s(z, 2), s(z, 3)};
    const T v(v_);
    if constexpr (kAsymmetric) {
      const T negative[kFrictionCoefficients] = {s(z, 4), s(z, 5), s(z, 6), s(z, 7)};
      AsymmetricFrictionParams<T> p{friction_params_from_array(coefficients, eps_),
                                    friction_params_from_array(negative, eps_)};
      return friction_force(v, p);
    } else {
      return friction_force(v, friction_params_from_array(coefficients, eps_));
    }
  }

  static ceres::CostFunction* Create(double v, double a, bool has_force, double force, double p_a, double p_b,
                                     double load, double weight_over_sigma, const ScaledParameters* scaling,
                                     double regularisation_velocity) {
    return new ceres::AutoDiffCostFunction<FrictionForceBalanceResidual, 1, Layout::kSize>(
        new FrictionForceBalanceResidual(v, a, has_force, force, p_a, p_b, load, weight_over_sigma, scaling,
                                         regularisation_velocity));
  }

 private:
  double v_, a_;
  bool has_force_;
  double force_, p_a_, p_b_, load_, w_;
  const ScaledParameters* scaling_;
  double eps_;
};

template <bool kAsymmetric>
class FrictionForceBalanceModel final : public FitModel {
 public:
  using Layout = FrictionLayout<kAsymmetric>;

  explicit FrictionForceBalanceModel(double regularisation_velocity) : eps_(regularisation_velocity) {
    const char* suffix[2] = {"_positive", "_negative"};
    for (int b = 0; b < Layout::kBranches; ++b)
      for (int i = 0; i < kFrictionCoefficients; ++i) {
        const ParameterInfo& info = kFrictionParameterTable[static_cast<std::size_t>(i)];
        table_.push_back(from_info(info, true, kAsymmetric ? std::string(info.name) + suffix[b] : ""));
      }
    // Force-balance terms (not friction physics): these rows belong to this fit.
    table_.push_back({"moving_mass", "m", "kg", 0.0, 0.0, 1.0e5, 100.0,
                      "moving mass reduced to the piston (fixed 0 = neglected)", false});
    table_.push_back({"force_offset", "F_0", "N", 0.0, -1.0e5, 1.0e5, 1.0e3,
                      "constant force: sensor offset or constant load", false});
    // Piston areas from the cylinder's table (used only when F is computed from pA, pB).
    table_.push_back(from_info(kDifferentialCylinderParameterTable[0], false));
    table_.push_back(from_info(kDifferentialCylinderParameterTable[1], false));
  }

  std::string name() const override { return "friction_force_balance"; }
  std::string parameter_set_model() const override { return "friction"; }
  std::map<std::string, bool> effects() const override { return {{"asymmetric_friction", kAsymmetric}}; }
  const std::vector<FitParameter>& parameters() const override { return table_; }
  std::vector<ModelSignal> signals() const override {
    return {{"friction_force", "N", "F_h - m a - F_load - F_0 against the friction map F_f(v)"}};
  }
  std::vector<std::vector<std::string>> required_inputs(const std::string&) const override {
    return {{"v"}, {"F", "pA+pB"}};
  }

  void add_residuals(const Experiment& e, const std::string&, double w, const ScaledParameters& scaling,
                     const ResidualSink& sink) const override {
    const Inputs in = inputs(e);
    for (std::size_t k = 0; k < e.size(); ++k)
      sink.add(FrictionForceBalanceResidual<kAsymmetric>::Create(
          (*in.v)[k], in.a[k], in.force != nullptr, in.force ? (*in.force)[k] : 0.0, in.p_a ? (*in.p_a)[k] : 0.0,
          in.p_b ? (*in.p_b)[k] : 0.0, in.load ? (*in.load)[k] : 0.0, w, &scaling, eps_));
  }

  SignalComparison compare(const Experiment& e, const std::string&, const std::vector<double>& theta) const override {
    const Inputs in = inputs(e);
    const ScaledParameters unit{std::vector<double>(theta.size(), 1.0)};
    SignalComparison c;
    c.input_name = "v";
    c.input = *in.v;
    for (std::size_t k = 0; k < e.size(); ++k) {
      const FrictionForceBalanceResidual<kAsymmetric> r((*in.v)[k], in.a[k], in.force != nullptr,
                                                        in.force ? (*in.force)[k] : 0.0, in.p_a ? (*in.p_a)[k] : 0.0,
                                                        in.p_b ? (*in.p_b)[k] : 0.0, in.load ? (*in.load)[k] : 0.0,
                                                        1.0, &unit, eps_);
      c.measured.push_back(r.measured_friction(theta.data()));
      c.predicted.push_back(r.predicted_friction(theta.data()));
    }
    return c;
  }

 private:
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
    const Signal* a = e.find("a");
    in.a = a ? a->values : differentiate(e.time, *in.v);
    if (const Signal* f = e.find("F")) {
      in.force = &f->values;
    } else {
      in.p_a = &e.require("pA", "the friction force balance (no actuator force F recorded)");
      in.p_b = &e.require("pB", "the friction force balance (no actuator force F recorded)");
    }
    if (const Signal* load = e.find("F_load")) in.load = &load->values;
    return in;
  }

  double eps_;
  std::vector<FitParameter> table_;
};

}  // namespace

std::unique_ptr<FitModel> make_friction_force_balance(const nlohmann::json& options, const JsonLocator& locator,
                                                      const std::string& options_pointer) {
  std::string variant = "symmetric";
  double eps = kFrictionParameterTable[4].default_value;
  for (const auto& [key, value] : options.items()) {
    const std::string p = json_pointer(options_pointer, key);
    if (key == "variant") {
      if (!value.is_string() || (value != "symmetric" && value != "asymmetric"))
        throw locator.error(p, "expected \"symmetric\" or \"asymmetric\"");
      variant = value.get<std::string>();
    } else if (key == "regularisation_velocity") {
      if (!value.is_number() || !(value.get<double>() > 0.0))
        throw locator.error(p, "expected a velocity > 0 [m/s] (smooth-sign width of the friction map)");
      eps = value.get<double>();
    } else {
      const std::string near = nearest_name(key, {"variant", "regularisation_velocity"});
      throw locator.error(p, "unknown option \"" + key + "\"" + (near.empty() ? "" : " (did you mean \"" + near + "\"?)") +
                                 " of friction_force_balance; expected variant, regularisation_velocity");
    }
  }
  if (variant == "asymmetric") return std::make_unique<FrictionForceBalanceModel<true>>(eps);
  return std::make_unique<FrictionForceBalanceModel<false>>(eps);
}

}  // namespace hydroid::fit
