#pragma once
// Proportional controller on the arm joint angle (report §"CONTROLLER TUNING": "the P-controller is
// used along with feedback ... the input is the boom reference angle").
//
//   e = theta_ref - theta                       control error [rad]
//   u = sat(Kp · e),  sat(y) = y - sp(y - 1) + sp(-y - 1),  sp = smooth_positive(., eps_u)
//
// u is the normalised valve command in [-1, 1] (the valve saturates it again; report Fig. 2). The
// smooth saturation is smooth_unit_saturation of models/valve/valve_dynamics.h: exactly odd, never
// beyond +-1, error <= eps_u/2 at the corners (eps_u = 0.01), < eps_u^2/(4 d) at a distance d from them.
//
// Sign: with the mechanism of models/mechanics/boom_mechanism.h, u > 0 extends the cylinder and turns
// the arm in (theta decreases), so a stabilising Kp is NEGATIVE, as the report's gains are
// (critical -0.2804 and -0.525, chosen -0.14025; the report does not state the units, most likely per
// degree of angle error: -0.14025 /deg = -8.036 /rad).
//
// Schematic:   theta_ref --(+)--[ Kp ]--[ sat ]--> u (to the valve)
//                          ^-
//                          +---- theta (joint sensor)

#include <array>

#include "models/core/parameter_fields.h"
#include "models/valve/valve_dynamics.h"

namespace hydroid {

/// P-controller parameters; one row each in kPControllerParameters.
template <typename T>
struct PControllerParams {
  T proportional_gain;  ///< Kp [1/rad], any sign (< 0 stabilises the boom system); report §Controller tuning
};

/// Regularisation width (numerical, fixed, not fitted).
struct PControllerSmoothing {
  double saturation_corner_width = 0.01;  ///< eps_u [-]: corner width of the smooth output saturation
};

inline constexpr ParameterInfo kPControllerParameters[] = {
    {"proportional_gain", "K_p", "1/rad", -8.036, -1.0e3, 1.0e3, 10.0,
     "report §Controller tuning (-0.14025, read as per degree)", "P gain from joint-angle error to valve command"},
};

template <typename T>
inline constexpr ParameterFields<PControllerParams<T>, T, 1> kPControllerFields = {
    HYDROID_FIELD(PControllerParams<T>, proportional_gain)};
static_assert(fields_match_table(kPControllerFields<double>, kPControllerParameters));

template <typename T>
PControllerParams<T> p_controller_defaults() {
  return params_from_defaults(kPControllerFields<T>, kPControllerParameters);
}

/// Valve command u = sat(Kp (theta_ref - theta)) in [-1, 1].
template <typename T>
T p_controller_output(const T& theta_ref, const T& theta, const PControllerParams<T>& p,
                      const PControllerSmoothing& smoothing = {}) {
  return smooth_unit_saturation(T(p.proportional_gain * (theta_ref - theta)), smoothing.saturation_corner_width);
}

}  // namespace hydroid
