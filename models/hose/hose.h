#pragma once
// Hose between a valve port and a cylinder chamber: one hydraulic volume (pressure build-up through
// the effective bulk modulus) followed by one orifice (the hose's flow resistance), report §"Hoses"
// (Fig. 11-12: "2 volume and 2 orifice blocks ... one volume and one orifice block acts as a hose to
// port A and the other to port B"). One HoseParams per cylinder line.
//
// Governing equations:
//
//   dp_h/dt = (B_h / V_h) · (q_in - q_out)                         volume (continuity, constant B_h, V_h)
//   q_out   = K_h · ssqrt(p_h - p_c),  ssqrt(dp) = dp / (dp^2 + dp_t^2)^(1/4)      orifice
//
// p_h: pressure in the hose volume; q_in: flow from the valve port into the hose; p_c: pressure at the
// downstream (cylinder) end; q_out: flow out of the hose into the cylinder chamber.
//
// B_h is an EFFECTIVE bulk modulus: oil compressibility in series with the radial expansion of the hose
// wall (1/B_h = 1/B_oil + 1/B_wall), typically 0.3-1 GPa for reinforced rubber hoses against ~1.5 GPa
// for oil. K_h follows from the pressure loss at a nominal flow: K_h = Q_n / sqrt(dp_n). The signed
// square root is regularised like the valve orifices: laminar below dp_t = 0.5 bar, relative error
// < 0.25 (dp_t/dp)^2 above it (1.6 % at the nominal 2 bar). dp_t also sets the stiffness of the
// node: the laminar conductance K_h / sqrt(dp_t) with the capacitance V_h / B_h gives the time
// constant V_h sqrt(dp_t) / (B_h K_h) = 7e-5 s for the hose defaults (an eigenvalue of 1.4e4 1/s that
// would bound an explicit step at ~1.4e-4 s). The boom therefore uses the parameters in another
// lumping of the same line: the orifice in series with the valve paths, the volume with the chamber
// (models/systems/boom.h, pressure_losses). (Hose flow at small drops is in fact laminar,
// Hagen-Poiseuille, so the laminar region is not unphysical.)
//
// Schematic (port 1 = valve side, port 2 = cylinder side; positive flow from 1 to 2):
//
//    valve port --q_in-->  [ volume V_h, p_h ]  --[ orifice K_h ]--q_out--> cylinder chamber (p_c)
//        (1)                                                                     (2)
//
// Values: the report gives no hose data in the extracted text; the defaults are assumed for a mid-size
// excavator arm line: 3 m of 3/4" (19 mm) hose, V_h = pi/4 0.019^2 3 = 8.5e-4 m^3, B_h = 7e8 Pa, and
// a loss of 2 bar at 100 L/min (K_h = 1.667e-3 / sqrt(2e5) = 3.727e-6 m^3/(s Pa^0.5)).

#include <array>
#include <cmath>

#include "models/core/parameter_fields.h"
#include "models/numerics/smooth.h"

namespace hydroid {

// ----------------------------------------------------------------------------------------------
// Declarations
// ----------------------------------------------------------------------------------------------

/// Hose parameters (SI); one row each in kHoseParameters.
template <typename T>
struct HoseParams {
  T volume;            ///< V_h [m^3], > 0; hose volume; assumed (3 m of 19 mm hose)
  T bulk_modulus;      ///< B_h [Pa], > 0; effective bulk modulus of oil and hose wall; assumed
  T flow_coefficient;  ///< K_h [m^3/(s Pa^0.5)], > 0; hose resistance q = K_h ssqrt(dp); assumed
};

/// Regularisation width (numerical, fixed, not fitted; see the header comment).
struct HoseSmoothing {
  double laminar_transition_pressure = 5.0e4;  ///< dp_t [Pa]: laminar region of the orifice's signed_sqrt
};

inline constexpr ParameterInfo kHoseParameters[] = {
    {"volume", "V_h", "m^3", 8.5e-4, 1e-6, 1e-2, 1e-3, "assumed (3 m of 19 mm hose; report gives no data)",
     "oil volume of the hose"},
    {"bulk_modulus", "B_h", "Pa", 7.0e8, 1e7, 2.0e9, 1e9, "assumed (reinforced rubber hose, effective)",
     "effective bulk modulus of oil and hose wall"},
    {"flow_coefficient", "K_h", "m^3/(s Pa^0.5)", 3.727e-6, 1e-8, 1e-3, 3.727e-6,
     "assumed (2 bar at 100 L/min)", "flow resistance of the hose, q = K_h sqrt(dp)"},
};

template <typename T>
inline constexpr ParameterFields<HoseParams<T>, T, 3> kHoseFields = {
    HYDROID_FIELD(HoseParams<T>, volume), HYDROID_FIELD(HoseParams<T>, bulk_modulus),
    HYDROID_FIELD(HoseParams<T>, flow_coefficient)};
static_assert(fields_match_table(kHoseFields<double>, kHoseParameters));

template <typename T>
HoseParams<T> hose_defaults();

/// dp_h/dt [Pa/s] = B_h / V_h (q_in - q_out).
template <typename T>
T hose_pressure_rate(const T& q_in, const T& q_out, const HoseParams<T>& p);

/// Orifice flow from the hose volume (p_h) to the downstream end (p_c) [m^3/s].
template <typename T>
T hose_outflow(const T& p_h, const T& p_c, const HoseParams<T>& p, const HoseSmoothing& smoothing = {});

/// Pressure drop p_h - p_c [Pa] that carries the flow q through the hose orifice (inverse of
/// hose_outflow for the regularised law; used for consistent initial states). A fixed 30 Newton
/// steps on the monotone signed_sqrt (concave for dp > 0, so the iterates approach the root from
/// one side) from the turbulent (|dp| > dp_t) or laminar estimate; no convergence test, so the Jet
/// derivative is that of the converged root (implicit-function derivative).
template <typename T>
T hose_pressure_drop(const T& q, const HoseParams<T>& p, const HoseSmoothing& smoothing = {});

// ----------------------------------------------------------------------------------------------
// Implementation
// ----------------------------------------------------------------------------------------------

template <typename T>
HoseParams<T> hose_defaults() {
  return params_from_defaults(kHoseFields<T>, kHoseParameters);
}

template <typename T>
T hose_pressure_rate(const T& q_in, const T& q_out, const HoseParams<T>& p) {
  return p.bulk_modulus / p.volume * (q_in - q_out);
}

template <typename T>
T hose_outflow(const T& p_h, const T& p_c, const HoseParams<T>& p, const HoseSmoothing& smoothing) {
  return p.flow_coefficient * signed_sqrt(T(p_h - p_c), smoothing.laminar_transition_pressure);
}

template <typename T>
T hose_pressure_drop(const T& q, const HoseParams<T>& p, const HoseSmoothing& smoothing) {
  using std::abs;
  using std::sqrt;
  const double dpt = smoothing.laminar_transition_pressure;
  const T r = q / p.flow_coefficient;  // target signed_sqrt(dp) [Pa^0.5]
  // Start: turbulent inverse r|r| where that is beyond the transition, laminar r sqrt(dp_t) otherwise.
  T dp = r * abs(r);
  if (abs(dp) < T(dpt)) dp = r * T(sqrt(dpt));
  for (int i = 0; i < 30; ++i) {
    // s(dp) = dp (dp^2 + dpt^2)^(-1/4);  s'(dp) = (dp^2/2 + dpt^2) (dp^2 + dpt^2)^(-5/4) > 0.
    const T w = dp * dp + T(dpt * dpt);
    const T s = dp / sqrt(sqrt(w));
    const T ds = (T(0.5) * dp * dp + T(dpt * dpt)) / (w * sqrt(sqrt(w)));
    dp = dp - (s - r) / ds;
  }
  return dp;
}

}  // namespace hydroid
