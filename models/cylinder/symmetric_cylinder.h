#pragma once
// Symmetric (double-rod, equal-area) hydraulic cylinder of the shaking-table actuator: chamber
// pressure dynamics with laminar cross-piston leakage and turbulent cross-port bleed (paper
// eqs. (1)-(6), Fig. 3).
//
// Schematic (yc = piston position relative to the cylinder body, 0 at mid-stroke, positive = extension
// towards side 2; q1 flows INTO side 1, q2 flows OUT of side 2, as in the paper's notation):
//
//          q1 |                                   | q2
//             v                                   ^
//     +-------+-----------------------------------+-------+
//     |  side 1: p1, v1 = V + A yc  |#|  side 2: p2, v2 = V - A yc  |
//  ===|=============================|#|=============================|===  rod (area A both sides)
//     +-----------------------------|#|-----------------------------+
//                         leakage Cl + bleed Cb: side 1 -> side 2
//                                  ---> yc > 0, fh > 0
//
// Governing equations:
//   q1 = A yc_dot + (v1 / B) p1_dot + Cl (p1 - p2) + Cb phi(p1 - p2)          (1)
//   q2 = A yc_dot - (v2 / B) p2_dot + Cl (p1 - p2) + Cb phi(p1 - p2)          (2)
//   phi(p) = sgn(p) sqrt(|p|)                                                 (3)
//   v1 = V + A yc,   v2 = V - A yc                                            (4), (5)
//   fh = (p1 - p2) A                                                          (6)
// solved for the pressure derivatives:
//   p1_dot = B / v1 (q1 - A yc_dot - q_l),   p2_dot = B / v2 (A yc_dot + q_l - q2),
//   q_l = Cl (p1 - p2) + Cb phi(p1 - p2)   (leakage + bleed, side 1 -> side 2).
// The end-of-stroke hydraulic buffer is not modelled (the paper does not describe it either).
//
// Regularisation and validity (STYLE §6):
//   * phi = signed_sqrt(dp, dp_t) (laminar core of width dp_t, relative error < 0.25 (dp_t/dp)^2).
//   * Minimum volume: the chamber volumes are kept above v_min (a dead volume, e.g. the manifold and
//     buffer) by v = v_min + smooth_positive(V +- A yc - v_min, eps_v); error <= eps_v / 2 at the
//     corner, < eps_v^2 / (4 (v - v_min)) inside the stroke (4e-12 m^3 at mid-stroke, 5e-9 relative).
//     This only keeps the equations finite if the piston is driven beyond its stroke; such states are
//     outside the model's validity.
//   * Cavitation: the integrated state p (the "pressure state") is not bounded. The physical pressure
//     used for flows, leakage and force is the smooth floor  p_phys = p_c + smooth_positive(p - p_c, eps_p)
//     at the cavitation (vapour / gas release) pressure p_c: a state below p_c means a cavity of
//     volume v (p_c - p) / B, which refills before the pressure rises again. With the cavitation
//     switch off, p_phys = p (pressures may then go below zero in simulation). Error of the floor:
//     <= eps_p / 2 at p = p_c, eps_p^2 / (4 (p - p_c)) above it (0.025 Pa at 100 bar for eps_p = 1e3 Pa).
//   Pressures are absolute [Pa].

#include <array>
#include <cstddef>

#include "models/core/parameter_fields.h"
#include "models/numerics/smooth.h"

namespace hydroid {

/// Cylinder parameters (SI). Field order = kSymmetricCylinderParameters.
template <typename T>
struct SymmetricCylinderParams {
  T piston_area;            ///< A [m^2], > 0; paper Table 2 (127 cm^2)
  T half_volume;            ///< V [m^3], > 0; oil volume one side at mid-stroke, incl. manifold; Table 2 (700 cm^3)
  T bulk_modulus;           ///< B [Pa], > 0; eqs. (1)-(2); value assumed (paper derives an effective B from Kh)
  T leakage_coefficient;    ///< Cl [m^3/(s Pa)] = [m^5/(N s)], >= 0; Table 2 (5 l/min at 70 bar)
  T bleed_coefficient;      ///< Cb [m^3/(s Pa^0.5)], >= 0; eqs. (1)-(2), (A24); value assumed (unreadable)
  T minimum_volume;         ///< v_min [m^3], 0 < v_min < V; dead volume floor of v1, v2; assumed
  T cavitation_pressure;    ///< p_c [Pa] (absolute), >= 0; floor of the physical pressure; assumed
};

/// Structural switches (system effects internal_leakage, cross_port_bleed; cavitation floor).
struct SymmetricCylinderEffects {
  bool internal_leakage = true;   ///< Cl term of eqs. (1)-(2)
  bool cross_port_bleed = true;   ///< Cb term of eqs. (1)-(2)
  bool cavitation = true;         ///< smooth pressure floor at p_c (see header)
};

/// Regularisation widths (numerical, fixed).
struct SymmetricCylinderSmoothing {
  double transition_pressure = 1.0e5;  ///< dp_t [Pa] of phi in the bleed term
  double volume_width = 1.0e-7;        ///< eps_v [m^3] of the minimum-volume floor (0.1 cm^3)
  double pressure_width = 1.0e3;       ///< eps_p [Pa] of the cavitation floor (10 mbar)
};

inline constexpr ParameterInfo kSymmetricCylinderParameters[] = {
    {"piston_area", "A", "m^2", 127e-4, 1e-4, 1.0, 127e-4, "paper Table 2", "piston annulus area (both sides)"},
    {"half_volume", "V", "m^3", 700e-6, 1e-6, 0.1, 700e-6, "paper Table 2, eqs. (4)-(5)",
     "oil volume on one side at mid-stroke, incl. manifold"},
    {"bulk_modulus", "B", "Pa", 1.4e9, 1e8, 2.5e9, 1.4e9, "paper eqs. (1)-(2); value assumed",
     "effective fluid bulk modulus"},
    {"leakage_coefficient", "Cl", "m^3/(s Pa)", 11.9e-12, 0.0, 1e-9, 1e-11, "paper Table 2 (5 l/min at 70 bar)",
     "laminar cross-piston leakage coefficient"},
    {"bleed_coefficient", "Cb", "m^3/(s Pa^0.5)", 6.3e-8, 0.0, 1e-6, 6.3e-8,
     "paper eqs. (1)-(2), (A24); value assumed (10 l/min at 70 bar)", "turbulent cross-port bleed coefficient"},
    {"minimum_volume", "v_min", "m^3", 70e-6, 1e-7, 700e-6, 70e-6, "assumed (10 % of V; not in paper)",
     "dead-volume floor of the chamber volumes"},
    {"cavitation_pressure", "p_c", "Pa", 0.0, 0.0, 1e5, 1e4, "assumed (vapour pressure ~ 0 abs.)",
     "floor of the physical chamber pressure"},
};

template <typename T>
inline constexpr ParameterFields<SymmetricCylinderParams<T>, T, 7> kSymmetricCylinderFields = {
    HYDROID_FIELD(SymmetricCylinderParams<T>, piston_area), HYDROID_FIELD(SymmetricCylinderParams<T>, half_volume),
    HYDROID_FIELD(SymmetricCylinderParams<T>, bulk_modulus),
    HYDROID_FIELD(SymmetricCylinderParams<T>, leakage_coefficient),
    HYDROID_FIELD(SymmetricCylinderParams<T>, bleed_coefficient),
    HYDROID_FIELD(SymmetricCylinderParams<T>, minimum_volume),
    HYDROID_FIELD(SymmetricCylinderParams<T>, cavitation_pressure)};
static_assert(fields_match_table(kSymmetricCylinderFields<double>, kSymmetricCylinderParameters));

template <typename T>
SymmetricCylinderParams<T> symmetric_cylinder_defaults();

/// Physical pressure from the pressure state (cavitation floor; identity when the switch is off).
template <typename T>
T physical_pressure(const T& p_state, const SymmetricCylinderParams<T>& p, const SymmetricCylinderEffects& e = {},
                    const SymmetricCylinderSmoothing& s = {});

/// Chamber volumes v1 = V + A yc, v2 = V - A yc (eqs. 4-5), floored smoothly at v_min.
template <typename T>
std::array<T, 2> chamber_volumes(const T& y_c, const SymmetricCylinderParams<T>& p,
                                 const SymmetricCylinderSmoothing& s = {});

/// Internal flow side 1 -> side 2: Cl dp + Cb phi(dp), dp = p1 - p2 (physical pressures).
template <typename T>
T internal_flow(const T& p1, const T& p2, const SymmetricCylinderParams<T>& p, const SymmetricCylinderEffects& e = {},
                const SymmetricCylinderSmoothing& s = {});

/// Hydraulic force fh = (p1 - p2) A (eq. 6), on physical pressures, positive extending.
template <typename T>
T hydraulic_force(const T& p1_state, const T& p2_state, const SymmetricCylinderParams<T>& p,
                  const SymmetricCylinderEffects& e = {}, const SymmetricCylinderSmoothing& s = {});

/// Pressure derivatives [p1_dot, p2_dot] [Pa/s] from eqs. (1)-(2). q1 into side 1, q2 out of side 2
/// [m^3/s], y_c [m], y_c_dot [m/s] relative to the cylinder body, p1, p2 pressure states [Pa].
template <typename T>
std::array<T, 2> cylinder_pressure_derivatives(const T& q1, const T& q2, const T& y_c, const T& y_c_dot,
                                               const T& p1_state, const T& p2_state,
                                               const SymmetricCylinderParams<T>& p,
                                               const SymmetricCylinderEffects& e = {},
                                               const SymmetricCylinderSmoothing& s = {});

/// Hydraulic stiffness at mid-stroke Kh = 2 B A^2 / V (eq. A23) [N/m], for checks and start values.
template <typename T>
T hydraulic_stiffness(const SymmetricCylinderParams<T>& p);

// ---------------------------------------------------------------------------------------------------
// Implementation

template <typename T>
SymmetricCylinderParams<T> symmetric_cylinder_defaults() {
  return params_from_defaults(kSymmetricCylinderFields<T>, kSymmetricCylinderParameters);
}

template <typename T>
T physical_pressure(const T& p_state, const SymmetricCylinderParams<T>& p, const SymmetricCylinderEffects& e,
                    const SymmetricCylinderSmoothing& s) {
  if (!e.cavitation) return p_state;
  return p.cavitation_pressure + smooth_positive(T(p_state - p.cavitation_pressure), s.pressure_width);
}

template <typename T>
std::array<T, 2> chamber_volumes(const T& y_c, const SymmetricCylinderParams<T>& p,
                                 const SymmetricCylinderSmoothing& s) {
  const T v1 = p.half_volume + p.piston_area * y_c;  // eq. (4)
  const T v2 = p.half_volume - p.piston_area * y_c;  // eq. (5)
  return {p.minimum_volume + smooth_positive(T(v1 - p.minimum_volume), s.volume_width),
          p.minimum_volume + smooth_positive(T(v2 - p.minimum_volume), s.volume_width)};
}

template <typename T>
T internal_flow(const T& p1, const T& p2, const SymmetricCylinderParams<T>& p, const SymmetricCylinderEffects& e,
                const SymmetricCylinderSmoothing& s) {
  const T dp = p1 - p2;
  T q = T(0.0);
  if (e.internal_leakage) q += p.leakage_coefficient * dp;
  if (e.cross_port_bleed) q += p.bleed_coefficient * signed_sqrt(dp, s.transition_pressure);
  return q;
}

template <typename T>
T hydraulic_force(const T& p1_state, const T& p2_state, const SymmetricCylinderParams<T>& p,
                  const SymmetricCylinderEffects& e, const SymmetricCylinderSmoothing& s) {
  return (physical_pressure(p1_state, p, e, s) - physical_pressure(p2_state, p, e, s)) * p.piston_area;  // eq. (6)
}

template <typename T>
std::array<T, 2> cylinder_pressure_derivatives(const T& q1, const T& q2, const T& y_c, const T& y_c_dot,
                                               const T& p1_state, const T& p2_state,
                                               const SymmetricCylinderParams<T>& p,
                                               const SymmetricCylinderEffects& e,
                                               const SymmetricCylinderSmoothing& s) {
  const auto v = chamber_volumes(y_c, p, s);
  const T q_l = internal_flow(physical_pressure(p1_state, p, e, s), physical_pressure(p2_state, p, e, s), p, e, s);
  const T q_piston = p.piston_area * y_c_dot;
  return {p.bulk_modulus / v[0] * (q1 - q_piston - q_l),   // eq. (1)
          p.bulk_modulus / v[1] * (q_piston + q_l - q2)};  // eq. (2)
}

template <typename T>
T hydraulic_stiffness(const SymmetricCylinderParams<T>& p) {
  return T(2.0) * p.bulk_modulus * p.piston_area * p.piston_area / p.half_volume;  // eq. (A23)
}

}  // namespace hydroid
