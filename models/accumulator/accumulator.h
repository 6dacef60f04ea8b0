#pragma once
// Hydraulic power supply of the shaking table: pump with relief valve and gas accumulator(s)
// (paper eqs. (20)-(24), Fig. 6, Sec. 3.2). The accumulator is only active when the actuators draw
// more than the available pump flow; otherwise the supply sits at the relief pressure Ps.
//
// Schematic:
//
//     power pack (Qp, relief at Ps) --q_p--> + ---- accumulator gas volume va, pressure pa
//                                            |
//                                            +--> sum_i q_si  (supply flow of the servovalves)
//
// Governing equations:
//   pa = Ps (Vs / va)^n                         (20)  polytropic gas law, n = 1.6 (paper)
//   Vs = P0 V0 / Ps                             (21)  gas volume at Ps (isothermal precharge)
//   va = Vs + integral (sum_i q_si - q_p) dt    (22)  => va_dot = q_d - q_p,  q_d = sum_i q_si
//   q_p = q_d  while the accumulator is full (va <= Vs) and q_d <= Qp      (23, missing in the text:
//              reconstructed: the relief valve dumps the surplus, the pump delivers the demand)
//   q_p = Qp   otherwise                        (24)
// so va_dot = max(q_d - Qp, 0) - max(Qp - q_d, 0) [va > Vs]: the gas expands while the demand exceeds
// the pump flow, and is recharged at the surplus Qp - q_d until va is back at Vs.
//
// Smooth implementation: va_dot = sp(q_d - Qp) - sp(Qp - q_d) g(va - Vs), sp = smooth_positive(., eps_q)
// (so sp(d) - sp(-d) = d exactly where g = 1) and g the C^1 cubic gate (0 for va <= Vs, 1 for
// va >= Vs + w_v). Deviations: for a full accumulator with demand below Qp the gas volume creeps by
// sp(q_d - Qp) < eps_q^2 / (4 (Qp - q_d)) until g balances it, i.e. va stays within
// w_v sqrt(eps_q^2 / (12 (Qp - q_d)^2)) of Vs; the refill slows inside the last w_v of gas volume.
// The gas volume must stay > 0 (physically va <= V0).
// Pressures are absolute [Pa].

#include <array>
#include <cmath>
#include <cstddef>

#include "models/core/parameter_fields.h"
#include "models/numerics/smooth.h"

namespace hydroid {

/// Accumulator / power-pack parameters (SI); one row each in kAccumulatorParameters (parameter_fields.h).
template <typename T>
struct AccumulatorParams {
  T supply_pressure;       ///< Ps [Pa], > 0; relief cracking pressure; paper Table 2 (275 bar), eq. (20)
  T accumulator_volume;    ///< V0 [m^3], > 0; total accumulator volume; eq. (21); value assumed
  T precharge_pressure;    ///< P0 [Pa], 0 < P0 < Ps; gas precharge; eq. (21); value assumed
  T polytropic_index;      ///< n [-], 1 <= n <= 1.7; eq. (20); paper: "reasonable average value n = 1.6"
  T pump_flow;             ///< Qp [m^3/s], > 0; available pump flow; eqs. (23)-(24); value assumed
};

/// Regularisation widths (numerical, fixed).
struct AccumulatorSmoothing {
  double flow_width = 1.0e-5;    ///< eps_q [m^3/s] (0.6 l/min) of the smooth positive parts of the flow balance
  double volume_width = 1.0e-4;  ///< w_v [m^3] (0.1 l) of the full-accumulator gate
};

inline constexpr ParameterInfo kAccumulatorParameters[] = {
    {"supply_pressure", "Ps", "Pa", 275e5, 1e6, 5e7, 275e5, "paper Table 2, eq. (20)",
     "design supply pressure (relief valve cracking pressure)"},
    {"accumulator_volume", "V0", "m^3", 0.1, 1e-3, 2.0, 0.1, "paper eq. (21); value assumed (100 l total)",
     "total accumulator volume (main + local)"},
    {"precharge_pressure", "P0", "Pa", 180e5, 1e6, 5e7, 180e5, "paper eq. (21); value assumed",
     "accumulator gas precharge pressure"},
    {"polytropic_index", "n", "-", 1.6, 1.0, 1.7, 1.6, "paper eq. (20)", "polytropic index of the gas"},
    {"pump_flow", "Qp", "m^3/s", 0.01, 1e-4, 0.2, 0.01, "paper eqs. (23)-(24); value assumed (600 l/min)",
     "available pump flow"},
};

template <typename T>
inline constexpr ParameterFields<AccumulatorParams<T>, T, 5> kAccumulatorFields = {
    HYDROID_FIELD(AccumulatorParams<T>, supply_pressure), HYDROID_FIELD(AccumulatorParams<T>, accumulator_volume),
    HYDROID_FIELD(AccumulatorParams<T>, precharge_pressure), HYDROID_FIELD(AccumulatorParams<T>, polytropic_index),
    HYDROID_FIELD(AccumulatorParams<T>, pump_flow)};
static_assert(fields_match_table(kAccumulatorFields<double>, kAccumulatorParameters));

template <typename T>
AccumulatorParams<T> accumulator_defaults();

/// Gas volume at the supply pressure, Vs = P0 V0 / Ps (eq. 21) [m^3]; the initial state va(0).
template <typename T>
T full_gas_volume(const AccumulatorParams<T>& p);

/// Supply pressure pa = Ps (Vs / va)^n (eq. 20) [Pa], va > 0.
template <typename T>
T accumulator_pressure(const T& va, const AccumulatorParams<T>& p);

/// Pump flow q_p (eqs. 23-24, smooth) [m^3/s] for total demand q_d.
template <typename T>
T pump_delivery(const T& va, const T& demand, const AccumulatorParams<T>& p, const AccumulatorSmoothing& s = {});

/// Gas volume derivative va_dot = q_d - q_p (eq. 22) [m^3/s].
template <typename T>
T accumulator_volume_derivative(const T& va, const T& demand, const AccumulatorParams<T>& p,
                                const AccumulatorSmoothing& s = {});

/// C^1 cubic gate: 0 for d <= 0, 1 for d >= width, 3 s^2 - 2 s^3 between (s = d / width).
template <typename T>
T accumulator_full_gate(const T& d, double width);

// ---------------------------------------------------------------------------------------------------
// Implementation

template <typename T>
AccumulatorParams<T> accumulator_defaults() {
  return params_from_defaults(kAccumulatorFields<T>, kAccumulatorParameters);
}

template <typename T>
T full_gas_volume(const AccumulatorParams<T>& p) {
  return p.precharge_pressure * p.accumulator_volume / p.supply_pressure;  // eq. (21)
}

template <typename T>
T accumulator_pressure(const T& va, const AccumulatorParams<T>& p) {
  using std::pow;
  return p.supply_pressure * pow(T(full_gas_volume(p) / va), p.polytropic_index);  // eq. (20)
}

template <typename T>
T accumulator_full_gate(const T& d, double width) {
  const T s = d / T(width);
  // Branches on state only; value and slope agree at both switches, so the gate is C^1.
  if (s <= T(0.0)) return T(0.0);
  if (s >= T(1.0)) return T(1.0);
  return s * s * (T(3.0) - T(2.0) * s);
}

template <typename T>
T accumulator_volume_derivative(const T& va, const T& demand, const AccumulatorParams<T>& p,
                                const AccumulatorSmoothing& s) {
  const T excess = demand - p.pump_flow;
  const T discharge = smooth_positive(excess, s.flow_width);     // demand above pump flow
  const T surplus = smooth_positive(T(-excess), s.flow_width);   // pump flow above demand
  return discharge - surplus * accumulator_full_gate(T(va - full_gas_volume(p)), s.volume_width);  // eqs. (22)-(24)
}

template <typename T>
T pump_delivery(const T& va, const T& demand, const AccumulatorParams<T>& p, const AccumulatorSmoothing& s) {
  return demand - accumulator_volume_derivative(va, demand, p, s);  // eq. (22): va_dot = q_d - q_p
}

}  // namespace hydroid
