#pragma once
// Servovalve spool dynamics: second-order lag with pure delay, spool velocity (slew-rate) limit and
// spool end stops, as implemented in the block diagram of paper Fig. 7.
//
// Governing equations (paper eqs. (16)-(17), Fig. 7):
//
//   x = V(s) u,      V(s) = e^{-sD} / ( s^2/wnv^2 + 2 zeta_v s / wnv + 1 )          (16), (17)
//
// Fig. 7 implements (16) with two constraints. Our reading of the (garbled) diagram:
//
//            u_d = u(t - D)                                 (a) slew limit      (b) end stops
//   u --[e^{-sD}]--(+)--[wnv^2]--(+)--[ 1/s ]--- v ---[ sat(+-Sr) ]--- v_s ---[ 1/s, stops ]--- x
//                   ^-                ^-      |                                                |
//                   |                 +-[2 zeta wnv]                                           |
//                   +------------------------------------------------------------------------+
//
//   v_dot = wnv^2 (u_d - x) - 2 zeta_v wnv v          (first-order lag 1/(s + 2 zeta_v wnv) of Fig. 7)
//   v_s   = clamp(v, -Sr, Sr)                          (block (a))
//   x_dot = 0    if x >= +1 and v_s > 0                (block (b))
//   x_dot = 0    if x <= -1 and v_s < 0
//   x_dot = v_s  otherwise
//
// Without the constraints, x_dot = v and s(s + 2 zeta wnv) x = wnv^2 (u_d - x), i.e. eq. (16): "if the
// constraints of blocks (a) and (b) are not contravened then this implementation reduces back to
// Eq. (16)". The state v is the (unsaturated) output of the lag; it equals dx/dt whenever neither limit
// is active, and exceeds Sr in magnitude while the slew limit is active.
//
// Positive directions: u, x, v positive opening the valve towards "P -> port 1, port 2 -> T"
// (see models/valve/servovalve.h). x is normalised: |x| <= 1 is full stroke.
//
// Smooth implementation (STYLE §6), so Jacobians exist for every state:
//   * block (a): v_s = Sr smooth_unit_saturation(v / Sr, eps_v / Sr); |v_s - clamp| <= eps_v / 2 at the
//     corners, < eps_v^2 / (4 d) at a distance d from a corner (eps_v = 1 % of Sr by default).
//   * block (b): x_dot = v_s^+ g(1 - x) - v_s^- g(x + 1), with v_s^+ - v_s^- = v_s exactly
//     (v_s^+ = smooth_positive(v_s, eps_s), eps_s = 1e-3 1/s, so a spool at rest inside the gate band
//     drifts by at most eps_s / 2 towards mid-stroke) and g the C^1 cubic gate g(d) = 3 s^2 - 2 s^3,
//     s = clamp(d / w, 0, 1): g = 0 at the stop (so |x| <= 1 holds exactly for the exact ODE), g = 1
//     at a distance >= w from it. Inside the band of width w the motion towards the stop is slowed
//     (the exact law stops abruptly). The gate makes the ODE stiff there: |d x_dot / d x| <= 1.5 Sr / w
//     (5e4 1/s for the defaults), so explicit integrators need h <~ 2.8 w / (1.5 Sr) ~ 50 us for RK4.
//   * the delay D is applied by the caller (the input u_d is already delayed); this header keeps no
//     history. For a fit of D, the caller may use an interpolated input or a Pade approximant.
//
// The same header serves the report's 4/3 proportional valve (report: secondorder_delay 0.03 s,
// omega 40.5 rad/s, eta 0.989, no slew limit): see kReportValveDynamicsParameters below.

#include <array>
#include <cstddef>

#include "models/core/parameter_fields.h"
#include "models/numerics/smooth.h"

namespace hydroid {

/// Valve spool dynamics parameters (SI).
template <typename T>
struct ValveDynamicsParams {
  T natural_frequency;  ///< wnv [rad/s], > 0; paper eq. (17) (value assumed: 150 Hz three-stage valve)
  T damping_ratio;      ///< zeta_v [-], > 0; paper eq. (17) (value assumed)
  T delay;              ///< D [s], >= 0; paper eq. (17) (value assumed); applied by the caller
  T slew_rate_limit;    ///< Sr [1/s] (normalised spool stroke per second), > 0; paper Table 2, Fig. 7
};

/// Structural switches (not parameters): which of the Fig. 7 constraints are modelled.
struct ValveDynamicsEffects {
  bool slew_rate_limit = true;   ///< block (a) of Fig. 7
  bool spool_saturation = true;  ///< block (b) of Fig. 7, |x| <= 1
};

/// Regularisation widths (numerical, not physical; not fitted). See the header comment for the error.
struct ValveDynamicsSmoothing {
  double slew_corner_width = 0.01;  ///< eps_v / Sr [-]: corner width of the slew clamp, relative to Sr
  double velocity_width = 1.0e-3;   ///< eps_s [1/s]: width of the sign split of v_s at the end stops
  double end_stop_width = 0.02;     ///< w [-]: band before |x| = 1 in which the end-stop gate acts
};

/// Parameter table, paper servovalve (actuator 5). Order matches kValveDynamicsFields.
inline constexpr ParameterInfo kValveDynamicsParameters[] = {
    {"natural_frequency", "wnv", "rad/s", 942.5, 50.0, 5000.0, 942.5,
     "paper eq. (17); value assumed (150 Hz three-stage servovalve for a 120 Hz table; paper value unreadable)",
     "natural frequency of the spool position response x/u"},
    {"damping_ratio", "zeta_v", "-", 0.7, 0.05, 3.0, 0.7,
     "paper eq. (17); value assumed (paper value unreadable)", "damping ratio of the spool response"},
    {"delay", "D", "s", 1.0e-3, 0.0, 0.05, 1.0e-3,
     "paper eq. (17); value assumed (paper value unreadable)", "pure delay of the spool response"},
    {"slew_rate_limit", "Sr", "1/s", 700.0, 10.0, 1.0e4, 700.0, "paper Table 2, Fig. 7",
     "maximum normalised spool velocity (second-stage flow limit)"},
};

/// Parameter table, report 4/3 proportional valve (report: Valve.secondorder_delay = 0.03,
/// Valve_omega = 40.5, Valve_eta = 0.989). The report models no slew limit: switch it off with
/// ValveDynamicsEffects{false, ...}; the Sr row is then unused.
inline constexpr ParameterInfo kReportValveDynamicsParameters[] = {
    {"natural_frequency", "omega", "rad/s", 40.5, 5.0, 500.0, 40.5, "report valve dynamics",
     "natural frequency of the spool position response"},
    {"damping_ratio", "eta", "-", 0.989, 0.05, 3.0, 0.989, "report valve dynamics",
     "damping ratio of the spool response"},
    {"delay", "D", "s", 0.03, 0.0, 0.2, 0.03, "report valve dynamics (secondorder_delay)",
     "pure delay of the spool response"},
    {"slew_rate_limit", "Sr", "1/s", 1.0e3, 1.0, 1.0e5, 1.0e3,
     "assumed (the report models no slew limit; unused unless switched on)",
     "maximum normalised spool velocity"},
};

/// Field order of the tables above (for generic parameter-vector access).
template <typename T>
inline constexpr ParameterFields<ValveDynamicsParams<T>, T, 4> kValveDynamicsFields = {
    HYDROID_FIELD(ValveDynamicsParams<T>, natural_frequency), HYDROID_FIELD(ValveDynamicsParams<T>, damping_ratio),
    HYDROID_FIELD(ValveDynamicsParams<T>, delay), HYDROID_FIELD(ValveDynamicsParams<T>, slew_rate_limit)};
static_assert(fields_match_table(kValveDynamicsFields<double>, kValveDynamicsParameters));
static_assert(fields_match_table(kValveDynamicsFields<double>, kReportValveDynamicsParameters));

/// Parameters from a table's default values (kValveDynamicsParameters by default).
template <typename T>
ValveDynamicsParams<T> valve_dynamics_defaults(const ParameterInfo (&table)[4] = kValveDynamicsParameters);

/// Time derivatives of the spool states.
template <typename T>
struct ValveDynamicsDerivative {
  T x_dot;  ///< dx/dt [1/s]
  T v_dot;  ///< dv/dt [1/s^2]
};

/// Odd smooth saturation to [-1, 1]: y - sp(y - 1) + sp(-y - 1), sp = smooth_positive(., eps).
/// Exactly odd (so 0 maps to 0), |error| <= eps / 2 at the corners y = +-1, < eps^2 / (4 d) at a distance
/// d from a corner; never exceeds 1 in magnitude.
template <typename T>
T smooth_unit_saturation(const T& y, double eps);

/// C^1 gate: 0 for d <= 0, 1 for d >= width, 3 s^2 - 2 s^3 in between (s = d / width).
template <typename T>
T end_stop_gate(const T& d, double width);

/// Spool velocity x_dot from the lag state v and position x (blocks (a), (b) of Fig. 7).
template <typename T>
T spool_velocity(const T& x, const T& v, const ValveDynamicsParams<T>& p, const ValveDynamicsEffects& effects = {},
                 const ValveDynamicsSmoothing& smoothing = {});

/// Right-hand side of Fig. 7. u_delayed = u(t - D) (the caller applies the delay).
template <typename T>
ValveDynamicsDerivative<T> valve_dynamics_derivative(const T& u_delayed, const T& x, const T& v,
                                                     const ValveDynamicsParams<T>& p,
                                                     const ValveDynamicsEffects& effects = {},
                                                     const ValveDynamicsSmoothing& smoothing = {});

// ---------------------------------------------------------------------------------------------------
// Implementation

template <typename T>
ValveDynamicsParams<T> valve_dynamics_defaults(const ParameterInfo (&table)[4]) {
  return params_from_defaults(kValveDynamicsFields<T>, table);
}

template <typename T>
T smooth_unit_saturation(const T& y, double eps) {
  return y - smooth_positive(T(y - T(1.0)), eps) + smooth_positive(T(-y - T(1.0)), eps);
}

template <typename T>
T end_stop_gate(const T& d, double width) {
  const T s = d / T(width);
  // Branches on state only; value and slope agree at both switches (0 and 1), so the gate is C^1.
  if (s <= T(0.0)) return T(0.0);
  if (s >= T(1.0)) return T(1.0);
  return s * s * (T(3.0) - T(2.0) * s);
}

template <typename T>
T spool_velocity(const T& x, const T& v, const ValveDynamicsParams<T>& p, const ValveDynamicsEffects& effects,
                 const ValveDynamicsSmoothing& smoothing) {
  // Block (a): slew-rate limit. Saturate v / Sr to [-1, 1] and scale back: identical to clamping v to
  // [-Sr, Sr] with corner width eps_v = slew_corner_width * Sr (Sr may be a fitted Jet).
  T v_s = v;
  if (effects.slew_rate_limit) {
    v_s = p.slew_rate_limit * smooth_unit_saturation(T(v / p.slew_rate_limit), smoothing.slew_corner_width);
  }
  if (!effects.spool_saturation) return v_s;
  // Block (b): end stops. v_s = v_plus - v_minus exactly, each part gated by the distance to its stop.
  const T v_plus = smooth_positive(v_s, smoothing.velocity_width);
  const T v_minus = v_plus - v_s;
  return v_plus * end_stop_gate(T(T(1.0) - x), smoothing.end_stop_width) -
         v_minus * end_stop_gate(T(x + T(1.0)), smoothing.end_stop_width);
}

template <typename T>
ValveDynamicsDerivative<T> valve_dynamics_derivative(const T& u_delayed, const T& x, const T& v,
                                                     const ValveDynamicsParams<T>& p,
                                                     const ValveDynamicsEffects& effects,
                                                     const ValveDynamicsSmoothing& smoothing) {
  const T& w = p.natural_frequency;
  ValveDynamicsDerivative<T> d{};
  d.x_dot = spool_velocity(x, v, p, effects, smoothing);
  // Fig. 7 lag: v_dot = wnv^2 (u_d - x) - 2 zeta_v wnv v.
  d.v_dot = w * w * (u_delayed - x) - T(2.0) * p.damping_ratio * w * v;
  return d;
}

}  // namespace hydroid
