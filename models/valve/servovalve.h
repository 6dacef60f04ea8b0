#pragma once
// Servovalve (third stage) flows of the shaking-table actuator: spool overlap, turbulent metering
// orifices, valve null leakage, and the manifold / valve-body pressure losses solved consistently
// with the orifices (paper eqs. (7)-(15), Fig. 5, Fig. 6).
//
// Schematic (4-way spool; positive x connects P -> port 1 and port 2 -> T):
//
//            pa (supply, from accumulator)                 Pr (return)
//               |  q_s                                        ^  q_r
//      ---------+----------------------------------------------+---------
//      | land a1: P->1 (x > 0)  land b1: 1->T (x < 0)     land a2: 2->T (x > 0)  land b2: P->2 (x < 0)
//      ---------+-------------------------------------------+------------
//               pv1                                         pv2          (pressures at the spool)
//               |  Kb, Kf (valve body + manifold, eq. 14)   |  Kb, Kf (eq. 15)
//               p1 --> q1 into cylinder side 1      p2 --> q2 OUT of cylinder side 2
//
// Governing equations:
//
//   Overlap (paper eqs. (7)-(9), Fig. 5; the extracted text is garbled). Our reading, consistent with
//   Fig. 5 (quadratic "overlap region" of width L, linear beyond with axis intercept L/2):
//       xv = sgn(x) x^2 / (2L)        for |x| <= L
//       xv = x - sgn(x) L / 2          for |x| >  L
//   Value (L/2) and slope (1) agree at |x| = L, and so do the derivatives with respect to L (-1/2):
//   the law is C^1 in x and in L. The quadratic x|x|/(2L) is evaluated exactly (x|x| is C^1 at 0, so
//   no regularisation is needed). With the overlap effect off, or L = 0, xv = x.
//
//   Orifices (paper eqs. (10)-(13)), phi(p) = sgn(p) sqrt(|p|) (eq. 3):
//       xv >= 0:  q1 = Kv xv phi(pa - pv1),     q2 = Kv xv phi(pv2 - Pr)
//       xv <  0:  q1 = Kv xv phi(pv1 - Pr),     q2 = Kv xv phi(pa - pv2)
//   Written without a branch on sgn(xv): each of the four lands has its own opening
//       a = xv^+ + x_n   (P->1 and 2->T),      b = xv^- + x_n   (1->T and P->2),
//   with xv^+ = smooth_positive(xv, eps_x), xv^- = xv^+ - xv (so xv^+ - xv^- = xv exactly) and x_n the
//   optional null-leakage opening of every land (valve_null_leakage effect; 0 when off).
//
//   Pressure losses (paper eqs. (14)-(15)), 1/Kl^2 = 1/Kb^2 + 1/Kf^2:
//       pv1 - p1 = sgn(q1) q1^2 / Kl^2,     p2 - pv2 = sgn(q2) q2^2 / Kl^2
//
//   Series solution (closed form, models/valve/series_orifice.h): each open land Kv a in series with
//   the loss restriction Kl is one orifice (1/(Kv a)^2 + 1/Kl^2)^(-1/2):
//       q = sgn(dp) sqrt( |dp| / (1/(Kv a)^2 + 1/Kb^2 + 1/Kf^2) ),
//       Ks(a) = Kv a Kl / sqrt((Kv a)^2 + Kl^2)        (the form used: finite and -> Kv a as a -> 0).
//   Hence, per port, with each open path in series with the loss restriction:
//       q1 = Ks(a) phi(pa - p1) - Ks(b) phi(p1 - Pr)
//       q2 = Ks(a) phi(p2 - Pr) - Ks(b) phi(pa - p2)
//       q_s = Ks(a) phi(pa - p1) + Ks(b) phi(pa - p2)        (supply flow drawn from pa; Fig. 6, eq. 22)
//       q_r = Ks(b) phi(p1 - Pr) + Ks(a) phi(p2 - Pr)        (flow to return)
//   and pv1, pv2 follow from (14)-(15) with the total port flows. When only one land per port is open
//   (|xv| >> eps_x, no null leakage) this is the exact simultaneous solution of (10)-(15). When both
//   lands of a port conduct (null leakage, |xv| ~ eps_x), the two paths are each put in series with
//   their own copy of Kl instead of sharing one (the exact junction needs an implicit solve); the
//   error is bounded by the loss drop of the smaller path, ((Kv b)/Kl)^2 relative, negligible for a
//   leakage opening.
//
// Regularisation (STYLE §6): phi(dp) = signed_sqrt(dp, dp_t), laminar below |dp| ~ dp_t, relative error
// < 0.25 (dp_t/dp)^2 above (0.25 % at 10 dp_t for the default dp_t = 1 bar). It is applied once to the
// whole series path, so the series identity above is exact for |dp| >> dp_t. The smooth positive part
// of xv opens every land by eps_x / 2 at xv = 0 (error < eps_x^2 / (4|xv|) away from 0): a null flow
// of Kv eps_x/2 sqrt(dp) per land, ~0.02 l/min for the defaults.
//
// Pressures are absolute [Pa]; flows [m^3/s]; x, xv normalised spool stroke [-].

#include <array>
#include <cmath>
#include <cstddef>

#include "models/core/parameter_fields.h"
#include "models/numerics/smooth.h"
#include "models/valve/series_orifice.h"

namespace hydroid {

/// Servovalve orifice and loss parameters (SI). Field order = kServovalveParameters.
template <typename T>
struct ServovalveParams {
  T flow_coefficient;       ///< Kv [m^3/(s Pa^0.5)], > 0; paper eqs. (10)-(13); value assumed (4e-6:
                            ///< 635 l/min per land at 70 bar; paper value unreadable)
  T overlap;                ///< L [-] (normalised stroke), > 0; paper eqs. (7)-(9), Fig. 5; value assumed
  T null_opening;           ///< x_n [-], >= 0; null leakage opening of every land; assumed (not in paper)
  T valve_body_coefficient; ///< Kb [m^3/(s Pa^0.5)], > 0; paper eqs. (14)-(15), Table 2 (600 l/min @ 70 bar)
  T manifold_coefficient;   ///< Kf [m^3/(s Pa^0.5)], > 0; paper eqs. (14)-(15), Table 2 (400 l/min @ 70 bar)
  T return_pressure;        ///< Pr [Pa], >= 0; paper Table 2 (5 bar), assumed constant (Sec. 3.1)
};

/// Structural switches (system effects valve_overlap, valve_null_leakage, pressure_losses).
struct ServovalveEffects {
  bool overlap = true;          ///< eqs. (7)-(9); off: xv = x
  bool null_leakage = false;    ///< land opening x_n added to all four lands; off: x_n = 0
  bool pressure_losses = true;  ///< eqs. (14)-(15); off: pv1 = p1, pv2 = p2
};

/// Regularisation widths (numerical, fixed, not fitted).
struct ServovalveSmoothing {
  double transition_pressure = 1.0e5;  ///< dp_t [Pa]: laminar/turbulent transition of phi
  double opening_width = 1.0e-4;       ///< eps_x [-]: width of the smooth positive part of xv
};

inline constexpr ParameterInfo kServovalveParameters[] = {
    {"flow_coefficient", "Kv", "m^3/(s Pa^0.5)", 4.0e-6, 1.0e-7, 1.0e-4, 4.0e-6,
     "paper eqs. (10)-(13); value assumed (paper value unreadable)", "servovalve land flow coefficient"},
    {"overlap", "L", "-", 0.02, 0.0, 0.2, 0.02, "paper eqs. (7)-(9), Fig. 5; value assumed",
     "width of the spool overlap region (normalised stroke)"},
    {"null_opening", "x_n", "-", 1.0e-3, 0.0, 0.05, 1.0e-3, "assumed (null leakage, not in paper)",
     "equivalent opening of every land at null (valve_null_leakage effect)"},
    {"valve_body_coefficient", "Kb", "m^3/(s Pa^0.5)", 3.78e-6, 1.0e-7, 1.0e-4, 3.78e-6,
     "paper eqs. (14)-(15), Table 2", "valve body pressure-loss flow coefficient"},
    {"manifold_coefficient", "Kf", "m^3/(s Pa^0.5)", 2.52e-6, 1.0e-7, 1.0e-4, 2.52e-6,
     "paper eqs. (14)-(15), Table 2", "manifold pressure-loss flow coefficient"},
    {"return_pressure", "Pr", "Pa", 5.0e5, 0.0, 5.0e6, 5.0e5, "paper Table 2", "return line pressure"},
};

template <typename T>
inline constexpr ParameterFields<ServovalveParams<T>, T, 6> kServovalveFields = {
    HYDROID_FIELD(ServovalveParams<T>, flow_coefficient), HYDROID_FIELD(ServovalveParams<T>, overlap),
    HYDROID_FIELD(ServovalveParams<T>, null_opening), HYDROID_FIELD(ServovalveParams<T>, valve_body_coefficient),
    HYDROID_FIELD(ServovalveParams<T>, manifold_coefficient), HYDROID_FIELD(ServovalveParams<T>, return_pressure)};
static_assert(fields_match_table(kServovalveFields<double>, kServovalveParameters));

template <typename T>
ServovalveParams<T> servovalve_defaults();

/// Effective orifice opening xv(x) of eqs. (7)-(9) (our reading, see header). L > 0.
template <typename T>
T overlap_opening(const T& x, const T& L);

/// Combined valve-body + manifold coefficient Kl = (1/Kb^2 + 1/Kf^2)^(-1/2) of eqs. (14)-(15).
template <typename T>
T loss_coefficient(const ServovalveParams<T>& p);

/// Pressure drop across the loss restriction for a flow q: sgn(q) q^2 / Kl^2 (eqs. (14)-(15)).
template <typename T>
T loss_pressure_drop(const T& q, const ServovalveParams<T>& p);

template <typename T>
struct ServovalveFlows {
  T xv;        ///< effective opening [-] (eqs. 7-9)
  T q1;        ///< flow into cylinder side 1 [m^3/s]
  T q2;        ///< flow out of cylinder side 2 [m^3/s]
  T q_supply;  ///< flow drawn from the supply pa [m^3/s] (q_si of eq. 22)
  T q_return;  ///< flow into the return Pr [m^3/s]
  T pv1;       ///< pressure at the spool, port 1 [Pa] (eq. 14)
  T pv2;       ///< pressure at the spool, port 2 [Pa] (eq. 15)
};

/// All valve flows for spool position x, supply pressure pa and cylinder pressures p1, p2.
template <typename T>
ServovalveFlows<T> servovalve_flows(const T& x, const T& pa, const T& p1, const T& p2, const ServovalveParams<T>& p,
                                    const ServovalveEffects& effects = {}, const ServovalveSmoothing& smoothing = {});

// ---------------------------------------------------------------------------------------------------
// Implementation

template <typename T>
ServovalveParams<T> servovalve_defaults() {
  return params_from_defaults(kServovalveFields<T>, kServovalveParameters);
}

template <typename T>
T overlap_opening(const T& x, const T& L) {
  using std::abs;
  // Branches compare state with a parameter; both sides agree in value, d/dx and d/dL at |x| = L.
  // L = 0 (no overlap) is the identity, the limit of both branches: the overlap effect nests the
  // model without it, as diagnosis' likelihood-ratio test assumes.
  if (!(L > T(0.0))) return x;
  if (x > L) return x - T(0.5) * L;
  if (x < -L) return x + T(0.5) * L;
  return x * abs(x) / (T(2.0) * L);
}

template <typename T>
T loss_coefficient(const ServovalveParams<T>& p) {
  return series_coefficient(p.valve_body_coefficient, p.manifold_coefficient);
}

template <typename T>
T loss_pressure_drop(const T& q, const ServovalveParams<T>& p) {
  return orifice_pressure_drop(q, loss_coefficient(p));
}

template <typename T>
ServovalveFlows<T> servovalve_flows(const T& x, const T& pa, const T& p1, const T& p2, const ServovalveParams<T>& p,
                                    const ServovalveEffects& effects, const ServovalveSmoothing& smoothing) {
  ServovalveFlows<T> f{};
  f.xv = effects.overlap ? overlap_opening(x, p.overlap) : x;
  const T xv_plus = smooth_positive(f.xv, smoothing.opening_width);
  const T xv_minus = xv_plus - f.xv;
  const T x_n = effects.null_leakage ? p.null_opening : T(0.0);
  const T a = xv_plus + x_n;   // lands P->1 and 2->T
  const T b = xv_minus + x_n;  // lands 1->T and P->2
  T Ka = p.flow_coefficient * a;
  T Kb = p.flow_coefficient * b;
  const T Kl = effects.pressure_losses ? loss_coefficient(p) : T(0.0);
  if (effects.pressure_losses) {
    Ka = series_coefficient(Ka, Kl);
    Kb = series_coefficient(Kb, Kl);
  }
  const double dp_t = smoothing.transition_pressure;
  const T& Pr = p.return_pressure;
  const T q_p1 = Ka * signed_sqrt(T(pa - p1), dp_t);  // P -> 1
  const T q_1t = Kb * signed_sqrt(T(p1 - Pr), dp_t);  // 1 -> T
  const T q_2t = Ka * signed_sqrt(T(p2 - Pr), dp_t);  // 2 -> T
  const T q_p2 = Kb * signed_sqrt(T(pa - p2), dp_t);  // P -> 2
  f.q1 = q_p1 - q_1t;
  f.q2 = q_2t - q_p2;
  f.q_supply = q_p1 + q_p2;
  f.q_return = q_1t + q_2t;
  if (effects.pressure_losses) {
    f.pv1 = p1 + orifice_pressure_drop(f.q1, Kl);  // eq. (14)
    f.pv2 = p2 - orifice_pressure_drop(f.q2, Kl);  // eq. (15)
  } else {
    f.pv1 = p1;
    f.pv2 = p2;
  }
  return f;
}

}  // namespace hydroid
