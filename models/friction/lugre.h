#pragma once
// Dynamic LuGre friction (Canudas de Wit, Olsson, Åström, Lischinsky 1995) for stick-slip and
// presliding of the cylinder seals; the dynamic counterpart of the static Stribeck map in
// models/friction/friction.h (report §2.2.1 uses the static map; LuGre is an extension).
//
// Governing equations (z = mean bristle deflection [m], v = piston velocity [m/s]):
//
//   g(v)   = Fc + (Fs - Fc) · exp(-(v / vs)^2)                 Stribeck magnitude (friction.h)
//   |v|e   = sqrt(v^2 + eps^2)                                 regularised |v| (smooth_abs)
//   dz/dt  = v - sigma0 · |v|e · z / g(v)                       bristle dynamics
//   F      = sigma0 · z + sigma1 · dz/dt + sigma2 · v           friction force, opposes v
//
// Steady sliding (dz/dt = 0): z_ss = g(v) · v / (sigma0 |v|e) and
//   F_ss = g(v) · v/sqrt(v^2 + eps^2) + sigma2 · v,
// which is EXACTLY friction_force(v) of friction.h with viscous_coefficient = sigma2 and the same eps.
// Presliding (|z| << g/sigma0, v small): dz/dt ≈ v, so F ≈ sigma0 · x + sigma1 · v: a spring of
// stiffness sigma0 below breakaway; breakaway displacement ≈ Fs / sigma0.
//
// Regularisation: |v| -> |v|e = sqrt(v^2 + eps^2) keeps dz/dt differentiable at v = 0. Deviation: at
// rest the bristles relax with time constant g / (sigma0 · eps) (80 s for the defaults, so holding a
// load over a test is unaffected); for |v| >> eps the relative error of |v| is 0.5 (eps/v)^2. eps is a
// fixed numerical constant (1e-6 m/s), much smaller than in the static map because here it does not
// set a stiffness.
//
// Schematic (port 1: piston rod; positive direction = extension):
//
//     barrel ====|~~~~ bristles z ~~~~|[#]=====>  v > 0, x > 0
//                     F = sigma0 z + sigma1 dz/dt + sigma2 v on the seal, -F on the piston

#include <array>
#include <cmath>

#include "models/core/parameter_fields.h"
#include "models/friction/friction.h"
#include "models/numerics/smooth.h"

namespace hydroid {

// ----------------------------------------------------------------------------------------------
// Declarations
// ----------------------------------------------------------------------------------------------

/// LuGre parameters; one row each in kLuGreParameters.
template <typename T>
struct LuGreParams {
  T static_force;        ///< F_s [N], >= coulomb_force; breakaway force; report §2.2.1 (5-10 % of F_max)
  T coulomb_force;       ///< F_c [N], >= 0; sliding friction; report §2.2.1 (10-40 % below F_s)
  T stribeck_velocity;   ///< v_s [m/s], > 0; Stribeck velocity; assumed
  T viscous_coefficient; ///< sigma_2 [N s/m], >= 0; viscous friction; assumed
  T bristle_stiffness;   ///< sigma_0 [N/m], > 0; presliding stiffness (breakaway at ~F_s/sigma_0); assumed
  T bristle_damping;     ///< sigma_1 [N s/m], >= 0; micro-damping of the bristles; assumed
};

/// Regularisation width (numerical, fixed, not fitted; see the header comment).
struct LuGreSmoothing {
  double regularisation_velocity = 1e-6;  ///< eps [m/s], > 0: width of the smooth |v|
};

inline constexpr ParameterInfo kLuGreParameters[] = {
    {"static_force", "F_s", "N", 8.0e3, 0.0, 5.0e4, 1.0e4, "report §2.2.1 (5-10 % of max. force); assumed value",
     "breakaway (static) friction force"},
    {"coulomb_force", "F_c", "N", 6.0e3, 0.0, 5.0e4, 1.0e4, "report §2.2.1 (10-40 % below F_s); assumed value",
     "Coulomb (sliding) friction force"},
    {"stribeck_velocity", "v_s", "m/s", 0.01, 1.0e-4, 0.5, 0.01, "assumed", "Stribeck velocity"},
    {"viscous_coefficient", "sigma_2", "N s/m", 2.0e4, 0.0, 1.0e6, 1.0e4, "assumed", "viscous friction coefficient"},
    {"bristle_stiffness", "sigma_0", "N/m", 1.0e8, 1.0e5, 1.0e10, 1.0e8,
     "assumed (breakaway displacement F_s/sigma_0 = 80 um)", "presliding (bristle) stiffness"},
    {"bristle_damping", "sigma_1", "N s/m", 1.0e5, 0.0, 1.0e7, 1.0e5, "assumed", "bristle micro-damping"},
};

template <typename T>
inline constexpr ParameterFields<LuGreParams<T>, T, 6> kLuGreFields = {
    HYDROID_FIELD(LuGreParams<T>, static_force),        HYDROID_FIELD(LuGreParams<T>, coulomb_force),
    HYDROID_FIELD(LuGreParams<T>, stribeck_velocity),   HYDROID_FIELD(LuGreParams<T>, viscous_coefficient),
    HYDROID_FIELD(LuGreParams<T>, bristle_stiffness),   HYDROID_FIELD(LuGreParams<T>, bristle_damping)};
static_assert(fields_match_table(kLuGreFields<double>, kLuGreParameters));

template <typename T>
LuGreParams<T> lugre_defaults();

/// The static Stribeck map that LuGre reproduces in steady sliding (same Fs, Fc, vs, sigma2; with
/// lugre_static_map_smoothing, the same eps).
template <typename T>
FrictionParams<T> lugre_static_map(const LuGreParams<T>& p);

/// The static map's smoothing with LuGre's eps.
inline FrictionSmoothing lugre_static_map_smoothing(const LuGreSmoothing& smoothing = {}) {
  return FrictionSmoothing{smoothing.regularisation_velocity};
}

/// dz/dt [m/s] of the bristle state.
template <typename T>
T lugre_bristle_rate(const T& z, const T& v, const LuGreParams<T>& p, const LuGreSmoothing& smoothing = {});

/// Friction force F [N] (opposes v; the piston sees -F).
template <typename T>
T lugre_force(const T& z, const T& v, const LuGreParams<T>& p, const LuGreSmoothing& smoothing = {});

/// Steady-sliding bristle deflection z_ss(v) [m] (dz/dt = 0); use it as a consistent initial state.
template <typename T>
T lugre_steady_bristle(const T& v, const LuGreParams<T>& p, const LuGreSmoothing& smoothing = {});

// ----------------------------------------------------------------------------------------------
// Implementation
// ----------------------------------------------------------------------------------------------

template <typename T>
LuGreParams<T> lugre_defaults() {
  return params_from_defaults(kLuGreFields<T>, kLuGreParameters);
}

template <typename T>
FrictionParams<T> lugre_static_map(const LuGreParams<T>& p) {
  return FrictionParams<T>{p.static_force, p.coulomb_force, p.stribeck_velocity, p.viscous_coefficient};
}

template <typename T>
T lugre_bristle_rate(const T& z, const T& v, const LuGreParams<T>& p, const LuGreSmoothing& smoothing) {
  const T g = stribeck_magnitude(v, lugre_static_map(p));
  return v - p.bristle_stiffness * smooth_abs(v, smoothing.regularisation_velocity) * z / g;
}

template <typename T>
T lugre_force(const T& z, const T& v, const LuGreParams<T>& p, const LuGreSmoothing& smoothing) {
  return p.bristle_stiffness * z + p.bristle_damping * lugre_bristle_rate(z, v, p, smoothing) + p.viscous_coefficient * v;
}

template <typename T>
T lugre_steady_bristle(const T& v, const LuGreParams<T>& p, const LuGreSmoothing& smoothing) {
  const T g = stribeck_magnitude(v, lugre_static_map(p));
  return g * v / (p.bristle_stiffness * smooth_abs(v, smoothing.regularisation_velocity));
}

}  // namespace hydroid
