#pragma once
// Mechanical compliance of one shaking-table actuator: cylinder mounting stiffness/damping with the
// cylinder body mass, the piston mass, and the pushrod/joint stiffness/damping to the table, with the
// actuator's share of the table mass (paper eqs. (25)-(29), Fig. 8, Table 1).
//
// Schematic (all displacements are deviations from the steady-state lengths, positive = extension,
// measured from the fixed reaction mass; the hydraulic force fh acts between body and piston):
//
//   ground |--[Km]--+                 fh ->            +--[Kp]--+
//          |--[Cm]--[ Mc cylinder body ]====[ Mp piston ]--[Cp]--[ table share Mt ]
//                   ym                      ya                   yt
//                   <------- yc = ya - ym ------>   ft (pushrod force, compression > 0)
//
// Governing equations:
//   ym = -fh / (Mc s^2 + Cm s + Km)                    (25)  Mc ym'' = -fh - Cm ym' - Km ym
//   ya - yt = ft / (Cp s + Kp)                         (26)  ft = Kp (ya - yt) + Cp (ya' - yt')
//   ft = fh - Mp s^2 ya                                (27)  Mp ya'' = fh - ft
//   ya = (Cp s + Kp) / (Mp s^2 + Cp s + Kp) (fh / (Cp s + Kp) + yt)    (28)  (follows from 26, 27)
//   yc = ya - ym                                       (29)  (LVDT: piston relative to the body)
//   Mt yt'' = ft                                       (A1)  single actuator with its share of the table
// For the seven-actuator table, yt'' comes from J M^-1 J^T ft instead (models/mechanics/table_geometry.h).
//
// fh here is the net force between body and piston: the hydraulic force (6) minus any piston
// friction (hydrostatic bearings make it small; paper Sec. 3.3), which reacts on the body.
//
// Effects: mount_compliance off => rigid mount (ym = ym' = 0 held); pushrod_compliance off => rigid
// pushrod: ya = yt, (Mp + Mt) ya'' = fh (ft = Mt ya''), the yt states then mirror ya.

#include <array>
#include <cstddef>

#include "models/core/parameter_fields.h"

namespace hydroid {

/// Actuator mechanical parameters (SI). Field order = kActuatorComplianceParameters.
template <typename T>
struct ActuatorComplianceParams {
  T mount_stiffness;   ///< Km [N/m], > 0; eq. (25); value assumed (paper: estimated, unreadable)
  T mount_damping;     ///< Cm [N s/m], >= 0; eq. (25), Cm/Km = Cp/Kp (A12); value assumed
  T body_mass;         ///< Mc [kg], > 0; cylinder body mass; eq. (25); value assumed
  T piston_mass;       ///< Mp [kg], > 0; piston + rod mass; eq. (27); value assumed
  T pushrod_stiffness; ///< Kp [N/m], > 0; pushrod + joints; eq. (26); value assumed
  T pushrod_damping;   ///< Cp [N s/m], >= 0; eq. (26); value assumed
  T table_mass_share;  ///< Mt [kg], > 0; table mass seen by this actuator (A1); Mt/2 of 23 t for the two
                       ///< x actuators (paper Table 2, Sec. 3.4)
};

struct ActuatorComplianceEffects {
  bool mount_compliance = true;    ///< eq. (25); off: rigid mount
  bool pushrod_compliance = true;  ///< eq. (26); off: rigid pushrod
};

inline constexpr ParameterInfo kActuatorComplianceParameters[] = {
    {"mount_stiffness", "Km", "N/m", 1.5e9, 1e7, 1e11, 1e9, "paper eq. (25); value assumed",
     "cylinder mounting stiffness"},
    {"mount_damping", "Cm", "N s/m", 3.0e4, 0.0, 1e7, 3e4, "paper eq. (25), (A12); value assumed (Cm/Km = 2e-5 s)",
     "cylinder mounting damping"},
    {"body_mass", "Mc", "kg", 800.0, 1.0, 1e4, 800.0, "paper eq. (25); value assumed", "cylinder body mass"},
    {"piston_mass", "Mp", "kg", 150.0, 1.0, 5e3, 150.0, "paper eq. (27); value assumed", "piston and rod mass"},
    {"pushrod_stiffness", "Kp", "N/m", 2.0e9, 1e7, 1e11, 1e9, "paper eq. (26); value assumed",
     "pushrod and joint axial stiffness"},
    {"pushrod_damping", "Cp", "N s/m", 4.0e4, 0.0, 1e7, 4e4, "paper eq. (26), (A12); value assumed (Cp/Kp = 2e-5 s)",
     "pushrod and joint damping"},
    {"table_mass_share", "Mt", "kg", 11500.0, 1.0, 1e6, 1e4, "paper Table 2 (23 t), shared by 2 x-actuators",
     "table mass seen by one actuator"},
};

template <typename T>
inline constexpr ParameterFields<ActuatorComplianceParams<T>, T, 7> kActuatorComplianceFields = {
    HYDROID_FIELD(ActuatorComplianceParams<T>, mount_stiffness),
    HYDROID_FIELD(ActuatorComplianceParams<T>, mount_damping),
    HYDROID_FIELD(ActuatorComplianceParams<T>, body_mass), HYDROID_FIELD(ActuatorComplianceParams<T>, piston_mass),
    HYDROID_FIELD(ActuatorComplianceParams<T>, pushrod_stiffness),
    HYDROID_FIELD(ActuatorComplianceParams<T>, pushrod_damping),
    HYDROID_FIELD(ActuatorComplianceParams<T>, table_mass_share)};
static_assert(fields_match_table(kActuatorComplianceFields<double>, kActuatorComplianceParameters));

/// Mechanical state, in this order: ym, ym', ya, ya', yt, yt' [m, m/s].
enum ActuatorMechanicsIndex : std::size_t { kYm = 0, kYmDot, kYa, kYaDot, kYt, kYtDot, kActuatorMechanicsSize };

template <typename T>
using ActuatorMechanicsState = std::array<T, kActuatorMechanicsSize>;

template <typename T>
ActuatorComplianceParams<T> actuator_compliance_defaults();

/// Pushrod force ft = Kp (ya - yt) + Cp (ya' - yt') (eq. 26) [N], compression (pushing the table) > 0.
template <typename T>
T pushrod_force(const ActuatorMechanicsState<T>& s, const ActuatorComplianceParams<T>& p);

/// Mount force on the body, Km ym + Cm ym' [N] (eq. 25); reacts on the ground.
template <typename T>
T mount_force(const ActuatorMechanicsState<T>& s, const ActuatorComplianceParams<T>& p);

/// State derivative with the table acceleration given (seven-actuator table: yt'' = [J M^-1 J^T ft]_i).
/// Needs pushrod compliance.
template <typename T>
ActuatorMechanicsState<T> actuator_mechanics_derivative(const ActuatorMechanicsState<T>& s, const T& fh,
                                                        const T& table_acceleration,
                                                        const ActuatorComplianceParams<T>& p,
                                                        bool mount_compliance = true);

/// State derivative of the single actuator with its table share (A1): Mt yt'' = ft.
template <typename T>
ActuatorMechanicsState<T> actuator_mechanics_derivative(const ActuatorMechanicsState<T>& s, const T& fh,
                                                        const ActuatorComplianceParams<T>& p,
                                                        const ActuatorComplianceEffects& e = {});

/// Relative piston displacement yc = ya - ym (eq. 29) and velocity.
template <typename T>
std::array<T, 2> relative_piston_motion(const ActuatorMechanicsState<T>& s);

// ---------------------------------------------------------------------------------------------------
// Implementation

template <typename T>
ActuatorComplianceParams<T> actuator_compliance_defaults() {
  return params_from_defaults(kActuatorComplianceFields<T>, kActuatorComplianceParameters);
}

template <typename T>
T pushrod_force(const ActuatorMechanicsState<T>& s, const ActuatorComplianceParams<T>& p) {
  return p.pushrod_stiffness * (s[kYa] - s[kYt]) + p.pushrod_damping * (s[kYaDot] - s[kYtDot]);  // eq. (26)
}

template <typename T>
T mount_force(const ActuatorMechanicsState<T>& s, const ActuatorComplianceParams<T>& p) {
  return p.mount_stiffness * s[kYm] + p.mount_damping * s[kYmDot];
}

template <typename T>
ActuatorMechanicsState<T> actuator_mechanics_derivative(const ActuatorMechanicsState<T>& s, const T& fh,
                                                        const T& table_acceleration,
                                                        const ActuatorComplianceParams<T>& p, bool mount_compliance) {
  ActuatorMechanicsState<T> d{};
  d[kYm] = mount_compliance ? s[kYmDot] : T(0.0);
  d[kYmDot] = mount_compliance ? T((-fh - mount_force(s, p)) / p.body_mass) : T(0.0);  // eq. (25)
  d[kYa] = s[kYaDot];
  d[kYaDot] = (fh - pushrod_force(s, p)) / p.piston_mass;  // eq. (27)
  d[kYt] = s[kYtDot];
  d[kYtDot] = table_acceleration;
  return d;
}

template <typename T>
ActuatorMechanicsState<T> actuator_mechanics_derivative(const ActuatorMechanicsState<T>& s, const T& fh,
                                                        const ActuatorComplianceParams<T>& p,
                                                        const ActuatorComplianceEffects& e) {
  if (e.pushrod_compliance) {
    return actuator_mechanics_derivative(s, fh, T(pushrod_force(s, p) / p.table_mass_share), p, e.mount_compliance);
  }
  // Rigid pushrod: piston and table share one motion (ya = yt), (Mp + Mt) ya'' = fh.
  ActuatorMechanicsState<T> d = actuator_mechanics_derivative(s, fh, T(0.0), p, e.mount_compliance);
  const T a = fh / (p.piston_mass + p.table_mass_share);
  d[kYa] = s[kYaDot];
  d[kYaDot] = a;
  d[kYt] = s[kYtDot];
  d[kYtDot] = a;
  return d;
}

template <typename T>
std::array<T, 2> relative_piston_motion(const ActuatorMechanicsState<T>& s) {
  return {s[kYa] - s[kYm], s[kYaDot] - s[kYmDot]};  // eq. (29)
}

}  // namespace hydroid
