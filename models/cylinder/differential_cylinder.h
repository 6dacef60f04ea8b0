#pragma once
// Differential (single-rod, double-acting) hydraulic cylinder: two chamber volumes with pressure
// build-up, internal leakage across the piston, hydraulic force, and smooth end stops
// (report §"Actuator Modelling", Fig. 9-10: "modelled using 2 volume blocks representing individual
// chambers"; friction from models/friction/friction.h is added by the system, report §2.2.1).
//
// Governing equations (x = piston position from the fully retracted stop, 0 <= x <= s; v = dx/dt):
//
//   V_A = V_0A + A_A x                 V_B = V_0B + A_B (s - x)                         chamber volumes
//   q_L = C_L (p_A - p_B)                                                                internal leakage
//   dp_A/dt = B / V_A · (q_A - A_A v - q_L)                                               chamber A
//   dp_B/dt = B / V_B · (q_B + A_B v + q_L)                                               chamber B
//   F_h = p_A A_A - p_B A_B                                                               hydraulic force
//   F_es  (end stops, below);  force on the rod towards the load: F_h + F_es - F_friction(v)
//
// End stops (stiff, smooth, with their OWN stiffness k_es and damping c_es, STYLE §5):
//   d_s = smooth_positive(x - s, w),   d_0 = smooth_positive(-x, w)     penetration beyond each stop
//   g_s = d_s^2 / (d_s^2 + w^2),       g_0 = d_0^2 / (d_0^2 + w^2)      contact weight in [0, 1)
//   F_es = -k_es d_s + k_es d_0 - c_es (g_s + g_0) v
// The damping is weighted by contact, so it vanishes off the stops (no sticking when leaving a stop:
// g -> 0 as the penetration -> 0). Deviation from a hard stop: inside the stroke at a distance d from
// a stop the spring part is k_es w^2 / (4 d) (0.25 N at d = 1 mm for the defaults) and the damping
// weight (w / (4 d))^2 (6.25e-8 at 1 mm: 0.02 N at 0.1 m/s); exactly at the stop the spring part is
// k_es w / 2 (500 N) and g = 0.2, i.e. the stop acts over a band of a few w = 1 um.
//
// Not modelled: cavitation (pressures may go below zero if the valve starves a chamber; the fit
// data stay above tank pressure), pressure-dependent bulk modulus, external leakage.
//
// Schematic (port A = cap side, port B = rod side; positive x, v, F = extension):
//
//              q_A |                         | q_B
//         +--------+----------+--------------+------+
//         |  chamber A  p_A   |#|  chamber B  p_B    |=========== rod ===> x, v, F > 0
//         |  V_A = V_0A+A_A x |#|  V_B = V_0B+A_B(s-x)|
//         +-------------------+-+-------------------+
//         x = 0 (retracted stop)                 x = s (extended stop)
//
// Values (mid-size excavator arm cylinder, assumed, the report's extracted text gives none): bore
// 100 mm, rod 60 mm: A_A = 7.854e-3 m^2, A_B = 5.027e-3 m^2; stroke 1.0 m; dead volumes 0.5 L
// each (end caps plus the steel pipes on the cylinder); oil bulk modulus 1.4 GPa (mineral oil with
// a little entrained air).

#include <array>
#include <cmath>

#include "models/core/parameter_fields.h"
#include "models/numerics/smooth.h"

namespace hydroid {

// ----------------------------------------------------------------------------------------------
// Declarations
// ----------------------------------------------------------------------------------------------

/// Cylinder parameters (SI); one row each in kDifferentialCylinderParameters.
template <typename T>
struct DifferentialCylinderParams {
  T area_A;               ///< A_A [m^2], > 0; piston (cap-side) area; assumed (bore 100 mm)
  T area_B;               ///< A_B [m^2], in (0, A_A); annulus (rod-side) area; assumed (rod 60 mm)
  T stroke;               ///< s [m], > 0; stroke between the end stops; assumed
  T dead_volume_A;        ///< V_0A [m^3], > 0; volume of chamber A at x = 0; assumed
  T dead_volume_B;        ///< V_0B [m^3], > 0; volume of chamber B at x = s; assumed
  T bulk_modulus;         ///< B [Pa], > 0; effective oil bulk modulus in the chambers; assumed
  T internal_leakage;     ///< C_L [m^3/(s Pa)], >= 0; leakage coefficient across the piston; assumed
  T end_stop_stiffness;   ///< k_es [N/m], > 0; stiffness of the end stops; assumed
  T end_stop_damping;     ///< c_es [N s/m], >= 0; damping of the end stops in contact; assumed
};

/// Regularisation width (numerical, fixed, not fitted; see the header comment for the error).
struct DifferentialCylinderSmoothing {
  double end_stop_width = 1.0e-6;  ///< w [m]: band over which the end-stop contact is smoothed
};

inline constexpr ParameterInfo kDifferentialCylinderParameters[] = {
    {"area_A", "A_A", "m^2", 7.854e-3, 1e-5, 1e-1, 7.854e-3, "assumed (bore 100 mm)", "piston (cap-side) area"},
    {"area_B", "A_B", "m^2", 5.027e-3, 1e-5, 1e-1, 5.027e-3, "assumed (bore 100 mm, rod 60 mm)",
     "annulus (rod-side) area"},
    {"stroke", "s", "m", 1.0, 1e-3, 10.0, 1.0, "assumed", "stroke between the end stops"},
    {"dead_volume_A", "V_0A", "m^3", 5.0e-4, 1e-7, 1e-2, 5e-4, "assumed", "chamber A volume at x = 0"},
    {"dead_volume_B", "V_0B", "m^3", 5.0e-4, 1e-7, 1e-2, 5e-4, "assumed", "chamber B volume at x = s"},
    {"bulk_modulus", "B", "Pa", 1.4e9, 1e8, 2.5e9, 1e9, "assumed (mineral oil)", "effective oil bulk modulus"},
    {"internal_leakage", "C_L", "m^3/(s Pa)", 1.0e-13, 0.0, 1e-10, 1e-13,
     "assumed (0.6 L/min at 100 bar)", "leakage coefficient across the piston"},
    {"end_stop_stiffness", "k_es", "N/m", 1.0e9, 1e6, 1e11, 1e9, "assumed (steel stop)", "end-stop stiffness"},
    {"end_stop_damping", "c_es", "N s/m", 3.0e6, 0.0, 1e9, 1e6,
     "assumed (~0.4 of critical for 1e4 kg at 1e9 N/m)", "end-stop damping while in contact"},
};

template <typename T>
inline constexpr ParameterFields<DifferentialCylinderParams<T>, T, 9> kDifferentialCylinderFields = {
    HYDROID_FIELD(DifferentialCylinderParams<T>, area_A),
    HYDROID_FIELD(DifferentialCylinderParams<T>, area_B),
    HYDROID_FIELD(DifferentialCylinderParams<T>, stroke),
    HYDROID_FIELD(DifferentialCylinderParams<T>, dead_volume_A),
    HYDROID_FIELD(DifferentialCylinderParams<T>, dead_volume_B),
    HYDROID_FIELD(DifferentialCylinderParams<T>, bulk_modulus),
    HYDROID_FIELD(DifferentialCylinderParams<T>, internal_leakage),
    HYDROID_FIELD(DifferentialCylinderParams<T>, end_stop_stiffness),
    HYDROID_FIELD(DifferentialCylinderParams<T>, end_stop_damping)};
static_assert(fields_match_table(kDifferentialCylinderFields<double>, kDifferentialCylinderParameters));

/// Structural switch (effect "internal_leakage").
struct DifferentialCylinderEffects {
  bool internal_leakage = true;  ///< false: C_L is not read, q_L = 0
};

template <typename T>
struct ChamberVolumes {
  T V_A;  ///< [m^3]
  T V_B;  ///< [m^3]
};

template <typename T>
struct ChamberPressureRates {
  T dp_A;  ///< dp_A/dt [Pa/s]
  T dp_B;  ///< dp_B/dt [Pa/s]
};

template <typename T>
DifferentialCylinderParams<T> differential_cylinder_defaults();

/// Chamber volumes at piston position x [m].
template <typename T>
ChamberVolumes<T> chamber_volumes(const T& x, const DifferentialCylinderParams<T>& p);

/// Internal leakage q_L = C_L (p_A - p_B) from A to B [m^3/s] (0 if the effect is off).
template <typename T>
T internal_leakage_flow(const T& p_A, const T& p_B, const DifferentialCylinderParams<T>& p,
                        const DifferentialCylinderEffects& effects = {});

/// Chamber pressure rates for inflows q_A (into A) and q_B (into B) [m^3/s].
template <typename T>
ChamberPressureRates<T> chamber_pressure_rates(const T& x, const T& v, const T& p_A, const T& p_B, const T& q_A,
                                               const T& q_B, const DifferentialCylinderParams<T>& p,
                                               const DifferentialCylinderEffects& effects = {});

/// Hydraulic force on the piston F_h = p_A A_A - p_B A_B [N], positive extending.
template <typename T>
T hydraulic_force(const T& p_A, const T& p_B, const DifferentialCylinderParams<T>& p);

/// End-stop force on the piston [N], positive extending (pushes back from the retracted stop).
template <typename T>
T end_stop_force(const T& x, const T& v, const DifferentialCylinderParams<T>& p,
                 const DifferentialCylinderSmoothing& smoothing = {});

// ----------------------------------------------------------------------------------------------
// Implementation
// ----------------------------------------------------------------------------------------------

template <typename T>
DifferentialCylinderParams<T> differential_cylinder_defaults() {
  return params_from_defaults(kDifferentialCylinderFields<T>, kDifferentialCylinderParameters);
}

template <typename T>
ChamberVolumes<T> chamber_volumes(const T& x, const DifferentialCylinderParams<T>& p) {
  return ChamberVolumes<T>{p.dead_volume_A + p.area_A * x, p.dead_volume_B + p.area_B * (p.stroke - x)};
}

template <typename T>
T internal_leakage_flow(const T& p_A, const T& p_B, const DifferentialCylinderParams<T>& p,
                        const DifferentialCylinderEffects& effects) {
  if (!effects.internal_leakage) return T(0.0);
  return p.internal_leakage * (p_A - p_B);
}

template <typename T>
ChamberPressureRates<T> chamber_pressure_rates(const T& x, const T& v, const T& p_A, const T& p_B, const T& q_A,
                                               const T& q_B, const DifferentialCylinderParams<T>& p,
                                               const DifferentialCylinderEffects& effects) {
  const ChamberVolumes<T> vol = chamber_volumes(x, p);
  const T q_L = internal_leakage_flow(p_A, p_B, p, effects);
  return ChamberPressureRates<T>{p.bulk_modulus / vol.V_A * (q_A - p.area_A * v - q_L),
                                 p.bulk_modulus / vol.V_B * (q_B + p.area_B * v + q_L)};
}

template <typename T>
T hydraulic_force(const T& p_A, const T& p_B, const DifferentialCylinderParams<T>& p) {
  return p_A * p.area_A - p_B * p.area_B;
}

template <typename T>
T end_stop_force(const T& x, const T& v, const DifferentialCylinderParams<T>& p,
                 const DifferentialCylinderSmoothing& smoothing) {
  const double w = smoothing.end_stop_width;
  const T d_s = smooth_positive(T(x - p.stroke), w);  // beyond the extended stop
  const T d_0 = smooth_positive(T(-x), w);            // beyond the retracted stop
  const T g_s = d_s * d_s / (d_s * d_s + T(w * w));
  const T g_0 = d_0 * d_0 / (d_0 * d_0 + T(w * w));
  return p.end_stop_stiffness * (d_0 - d_s) - p.end_stop_damping * (g_s + g_0) * v;
}

}  // namespace hydroid
