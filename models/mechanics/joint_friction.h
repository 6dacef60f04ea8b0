#pragma once
// Ball-joint friction of the shaking-table actuators (paper Sec. 3.3): "a friction torque which
// opposes the resultant angular velocity experienced by the joint. A constant friction torque is used
// ... an improvement would be to increase the friction torque as a function of joint force when the
// force is high."
//
// Schematic (one ball joint; w = angular velocity of the ball relative to its socket, F = force
// transmitted by the joint along the actuator):
//
//        socket  ( (o) )  ball --- pushrod --> F
//                   w (vector)     tau = friction torque on the ball, opposing w
//
// Governing equations:
//   |tau| = T0 + k_F |F|                        (constant preload torque + optional force-dependent part)
//   tau   = -|tau| w / |w|                      (opposes the resultant angular velocity)
// Regularisation (STYLE §6): w / |w| -> w / sqrt(|w|^2 + eps_w^2) (the vector form of smooth_sign);
// |F| -> smooth_abs(F, eps_F). For |w| >> eps_w the magnitude error is < 0.5 (eps_w/|w|)^2 relative;
// below eps_w the joint behaves as a rotational damper of coefficient |tau| / eps_w ("sticking" is
// modelled as a steep viscous region). k_F = 0 (force_dependent_friction off) gives the paper's model.
//
// For the one-degree-of-freedom axial actuator model (models/systems/actuator.h) the joints' rotation
// is not a state; their friction is lumped into a small axial Coulomb force there.

#include <array>
#include <cstddef>

#include "models/core/parameter_fields.h"
#include "models/numerics/smooth.h"

namespace hydroid {

/// Ball-joint friction parameters (SI). Field order = kJointFrictionParameters.
template <typename T>
struct JointFrictionParams {
  T preload_torque;        ///< T0 [N m], >= 0; constant friction torque (joint preload); Sec. 3.3; value assumed
  T force_coefficient;     ///< k_F [m], >= 0; torque increase per N of joint force (~ mu r); assumed
};

struct JointFrictionEffects {
  bool force_dependent = false;  ///< k_F |F| term (the paper's suggested improvement)
};

struct JointFrictionSmoothing {
  double angular_velocity_width = 1.0e-3;  ///< eps_w [rad/s] of the smooth direction of w
  double force_width = 10.0;               ///< eps_F [N] of smooth |F|
};

inline constexpr ParameterInfo kJointFrictionParameters[] = {
    {"preload_torque", "T0", "N m", 50.0, 0.0, 5e3, 50.0, "paper Sec. 3.3 (constant torque); value assumed",
     "constant ball-joint friction torque"},
    {"force_coefficient", "k_F", "m", 1.0e-3, 0.0, 0.05, 1e-3,
     "paper Sec. 3.3 (suggested improvement); assumed (mu 0.02 x ball radius 0.05 m)",
     "ball-joint friction torque per unit joint force"},
};

template <typename T>
inline constexpr ParameterFields<JointFrictionParams<T>, T, 2> kJointFrictionFields = {
    HYDROID_FIELD(JointFrictionParams<T>, preload_torque), HYDROID_FIELD(JointFrictionParams<T>, force_coefficient)};
static_assert(fields_match_table(kJointFrictionFields<double>, kJointFrictionParameters));

template <typename T>
JointFrictionParams<T> joint_friction_defaults();

/// Friction torque magnitude T0 + k_F |F| [N m].
template <typename T>
T joint_friction_magnitude(const T& joint_force, const JointFrictionParams<T>& p, const JointFrictionEffects& e = {},
                           const JointFrictionSmoothing& s = {});

/// Friction torque vector on the ball [N m] for angular velocity w [rad/s] and joint force F [N].
template <typename T>
std::array<T, 3> joint_friction_torque(const std::array<T, 3>& w, const T& joint_force,
                                       const JointFrictionParams<T>& p, const JointFrictionEffects& e = {},
                                       const JointFrictionSmoothing& s = {});

// ---------------------------------------------------------------------------------------------------
// Implementation

template <typename T>
JointFrictionParams<T> joint_friction_defaults() {
  return params_from_defaults(kJointFrictionFields<T>, kJointFrictionParameters);
}

template <typename T>
T joint_friction_magnitude(const T& joint_force, const JointFrictionParams<T>& p, const JointFrictionEffects& e,
                           const JointFrictionSmoothing& s) {
  if (!e.force_dependent) return p.preload_torque;
  return p.preload_torque + p.force_coefficient * smooth_abs(joint_force, s.force_width);
}

template <typename T>
std::array<T, 3> joint_friction_torque(const std::array<T, 3>& w, const T& joint_force,
                                       const JointFrictionParams<T>& p, const JointFrictionEffects& e,
                                       const JointFrictionSmoothing& s) {
  // |w| regularised: smooth_abs of the norm, written as sqrt(|w|^2 + eps^2) without a sqrt(|w|^2) at 0.
  const T w2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  using std::sqrt;
  const T scale = -joint_friction_magnitude(joint_force, p, e, s) /
                  sqrt(T(w2 + T(s.angular_velocity_width * s.angular_velocity_width)));
  return {scale * w[0], scale * w[1], scale * w[2]};
}

}  // namespace hydroid
