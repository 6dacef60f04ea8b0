#pragma once
// Static friction map of a hydraulic cylinder: static (breakaway), Coulomb and viscous friction
// joined by a Stribeck curve, regularised so that it is smooth at v = 0 (report §2.2.1 "Friction
// Model", Fig. 7-8; the report gives the law only as a block diagram, the form below is the
// standard Stribeck map its parameters Fs, Fc describe).
//
// Governing equations (v = piston velocity relative to the barrel, F = friction force on the piston,
// acting AGAINST the motion, so the piston sees -F):
//
//   g(v)  = Fc + (Fs - Fc) · exp(-(v / vs)^2)                Stribeck magnitude, g(0) = Fs, g(inf) = Fc
//   s(v)  = v / sqrt(v^2 + eps^2)                            regularised sign (smooth_sign, eps = v_reg)
//   F(v)  = g(v) · s(v) + b · v                              symmetric map
//
// Asymmetric variant (separate coefficients for extension v > 0 and retraction v < 0):
//
//   w(v)  = (1 + s(v)) / 2                                   smooth weight, w -> 1 for v >> eps, 0 for v << -eps
//   F(v)  = w(v) · [g+(v) s(v) + b+ v] + (1 - w(v)) · [g-(v) s(v) + b- v]
//
// Regularisation (STYLE §6): the exact law has a jump of 2·Fs at v = 0 (set-valued stiction). Here
// F(0) = 0 with slope dF/dv(0) = Fs/eps + b, and for |v| >> eps the relative error of the Coulomb part
// is |s(v) - sign(v)| < 0.5 (eps/v)^2 (0.5 % at v = 10 eps). So "sticking" is modelled as a very
// viscous region |v| < ~eps: a load below Fs creeps at about v ≈ F·eps/Fs instead of standing still.
// The default eps = 1 mm/s keeps that creep below 1 mm/s while the stiction slope (≈ 5e6 N s/m for
// Fs = 5 kN) stays integrable with explicit steps of ~1e-4 s for the ~1e4 kg equivalent mass of an
// excavator arm at its cylinder. For genuine sticking with presliding displacement use models/friction/lugre.h.
// In the asymmetric map the weight w also blends the two branches over |v| ≲ eps, where both are ≈ 0.
//
// Schematic (one port: the piston rod; positive direction = extension):
//
//        barrel (fixed)        piston/rod
//     ==============|====[#]=============>  v > 0  (port 1: velocity in, force out)
//                         <-- F(v) on the piston opposes v
//
// Report values: "Fs is 5-10 % of the maximum cylinder force, Fc is 10-40 % smaller than Fs". For the
// arm cylinder of models/mechanics/boom_mechanism.h (bore 100 mm, 20 MPa: F_max ≈ 157 kN) that gives
// Fs ≈ 8-16 kN; the report's tuned values are not in the extracted text, so the defaults below are
// assumed from that rule (Fs = 8 kN, Fc = 6 kN) and meant as fit start values.

#include <array>
#include <cmath>

#include "models/core/parameter_fields.h"
#include "models/numerics/smooth.h"

namespace hydroid {

// ----------------------------------------------------------------------------------------------
// Declarations
// ----------------------------------------------------------------------------------------------

/// Stribeck friction map parameters (symmetric); one row each in kFrictionParameters.
template <typename T>
struct FrictionParams {
  T static_force;         ///< F_s [N], >= coulomb_force; breakaway force at v -> 0; report §2.2.1 (5-10 % of F_max)
  T coulomb_force;        ///< F_c [N], >= 0; sliding friction level; report §2.2.1 (10-40 % below F_s)
  T stribeck_velocity;    ///< v_s [m/s], > 0; width of the Stribeck drop from F_s to F_c; assumed (not in report)
  T viscous_coefficient;  ///< b [N s/m], >= 0; viscous friction slope; assumed (not in report)
};

/// Asymmetric Stribeck map: one coefficient set for extension (v > 0), one for retraction (v < 0).
template <typename T>
struct AsymmetricFrictionParams {
  FrictionParams<T> positive;  ///< coefficients used for v > 0 (extension)
  FrictionParams<T> negative;  ///< coefficients used for v < 0 (retraction)
};

/// Regularisation width (numerical, fixed, not fitted; see the header comment for the error).
struct FrictionSmoothing {
  double regularisation_velocity = 1e-3;  ///< eps [m/s], > 0: width of the smooth sign
};

inline constexpr ParameterInfo kFrictionParameters[] = {
    {"static_force", "F_s", "N", 8.0e3, 0.0, 5.0e4, 1.0e4, "report §2.2.1 (5-10 % of max. force); assumed value",
     "breakaway (static) friction force"},
    {"coulomb_force", "F_c", "N", 6.0e3, 0.0, 5.0e4, 1.0e4, "report §2.2.1 (10-40 % below F_s); assumed value",
     "Coulomb (sliding) friction force"},
    {"stribeck_velocity", "v_s", "m/s", 0.01, 1.0e-4, 0.5, 0.01, "assumed (Stribeck map, not in report)",
     "velocity scale of the drop from static to Coulomb friction"},
    {"viscous_coefficient", "b", "N s/m", 2.0e4, 0.0, 1.0e6, 1.0e4, "assumed (not in report)",
     "viscous friction coefficient"},
};

template <typename T>
inline constexpr ParameterFields<FrictionParams<T>, T, 4> kFrictionFields = {
    HYDROID_FIELD(FrictionParams<T>, static_force), HYDROID_FIELD(FrictionParams<T>, coulomb_force),
    HYDROID_FIELD(FrictionParams<T>, stribeck_velocity), HYDROID_FIELD(FrictionParams<T>, viscous_coefficient)};
static_assert(fields_match_table(kFrictionFields<double>, kFrictionParameters));

/// Parameters at the table defaults.
template <typename T>
FrictionParams<T> friction_defaults();

/// Stribeck magnitude g(v) = Fc + (Fs - Fc) exp(-(v/vs)^2) [N], even in v, g(0) = Fs.
template <typename T>
T stribeck_magnitude(const T& v, const FrictionParams<T>& p);

/// Friction force F(v) [N] (opposes v; the piston sees -F): g(v)·smooth_sign(v, eps) + b·v.
template <typename T>
T friction_force(const T& v, const FrictionParams<T>& p, const FrictionSmoothing& smoothing = {});

/// Asymmetric friction force [N]: smooth blend of the positive and negative branch (see header).
template <typename T>
T friction_force(const T& v, const AsymmetricFrictionParams<T>& p, const FrictionSmoothing& smoothing = {});

// ----------------------------------------------------------------------------------------------
// Implementation
// ----------------------------------------------------------------------------------------------

template <typename T>
FrictionParams<T> friction_defaults() {
  return params_from_defaults(kFrictionFields<T>, kFrictionParameters);
}

template <typename T>
T stribeck_magnitude(const T& v, const FrictionParams<T>& p) {
  using std::exp;
  const T r = v / p.stribeck_velocity;
  return p.coulomb_force + (p.static_force - p.coulomb_force) * exp(-(r * r));
}

template <typename T>
T friction_force(const T& v, const FrictionParams<T>& p, const FrictionSmoothing& smoothing) {
  return stribeck_magnitude(v, p) * smooth_sign(v, smoothing.regularisation_velocity) + p.viscous_coefficient * v;
}

template <typename T>
T friction_force(const T& v, const AsymmetricFrictionParams<T>& p, const FrictionSmoothing& smoothing) {
  const T s = smooth_sign(v, smoothing.regularisation_velocity);
  const T w = T(0.5) * (T(1.0) + s);
  const T f_pos = stribeck_magnitude(v, p.positive) * s + p.positive.viscous_coefficient * v;
  const T f_neg = stribeck_magnitude(v, p.negative) * s + p.negative.viscous_coefficient * v;
  return w * f_pos + (T(1.0) - w) * f_neg;
}

}  // namespace hydroid
