#pragma once
// Planar boom/arm mechanism of the excavator (report §"MECHANISM", §"Sim Mechanics", §"Cylinder
// Kinematics", Fig. 13-14): the boom is welded to the ground (world frame), the arm turns about a
// revolute joint at the boom tip, and the arm cylinder between a point A on the boom and a point B on
// the arm drives it. Gravity acts along -y.
//
// Frames and geometry (all in the x-y plane, z out of the page, angles counter-clockwise positive):
//   * world = boom frame, origin at the boom-arm joint J (the report's boom CS3 / arm CS1);
//   * arm frame: origin J, x-axis along the arm from J to the bucket joint (arm CS3), turned by the
//     joint angle theta against the world x-axis (the report's "Mean JointAngle");
//   * a = (a_x, a_y): cylinder base pin on the boom (boom CS2), world coordinates;
//   * b = (b_x, b_y): cylinder rod-eye pin on the arm (arm CS4), arm coordinates;
//   * c = (c_x, c_y): centre of gravity of arm plus bucket (arm CG), arm coordinates.
//
//                       y ^
//        A (a, boom) o    |      B(theta) = R(theta) b   (lever above the joint)
//                     \___|________o
//          cylinder L:  ==|==>     |  r_B
//                         J (joint, origin) ----> x
//                          \.
//                           \.  arm axis at angle theta (here ~ -60 deg, pointing down-forward)
//                            \.
//                             o CG (c)      gravity: -m g y
//
// Governing equations:
//   r_B  = R(theta) b,   d = r_B - a,   L = |d|,   e = d / L                    cylinder length, unit vector
//   x    = L - L_0                                                            piston position (0 = retracted)
//   v    = e · (omega z x r_B)  = omega (r_B x e)_z = dL/dt                  report: "unit vector · velocity
//                                                                              difference of B and A" (A fixed)
//   tau_c = (r_B x F e)_z = F (r_B x e)_z                                     report: "cross product"
//   tau_g = (r_G x (0, -m g))_z = -m g r_G,x,   r_G = R(theta) c
//   I_J domega/dt = tau_c + tau_g,   dtheta/dt = omega                        arm about the joint
// Virtual work: tau_c omega = F v exactly (tested). Law of cosines: L^2 = |a|^2 + |b|^2 - 2|a||b|
// cos(theta + angle(b) - angle(a)) (tested).
//
// Positive directions: F > 0 pushes B away from A (cylinder extension); with the geometry below,
// extension turns the arm IN (theta decreases, dL/dtheta < 0), as on an excavator's arm cylinder.
// This matches the report's NEGATIVE critical P gains (u = Kp (theta_ref - theta), u > 0 extends).
//
// Geometry (assumed, mid-size excavator arm; the report's CS coordinates are not in the extracted text):
//   a = (-2.20, 0.55) m, b = (-0.55, 0.05) m (arm lever of 0.55 m behind the joint),
//   c = (1.40, 0) m, m = 1100 kg (arm + bucket), I_J = 3100 kg m^2 (= m |c|^2 + m (3.2 m)^2/12, a 3.2 m
//   slender arm), L_0 = 1.75 m retracted pin-to-pin length; with a 1.0 m stroke the reachable angles are
//   about -155 deg (x = s) to -25 deg (x = 0). The report's steps -50 deg -> -115 deg lie at
//   x = 0.137 m and x = 0.728 m, with lever arms |r_B x e| = 0.44 m and 0.49 m.

#include <array>
#include <cmath>

#include "models/core/parameter_fields.h"

namespace hydroid {

// ----------------------------------------------------------------------------------------------
// Declarations
// ----------------------------------------------------------------------------------------------

/// Mechanism parameters (SI); one row each in kBoomMechanismParameters.
template <typename T>
struct BoomMechanismParams {
  T boom_point_x;         ///< a_x [m]; cylinder base pin on the boom, world x from the joint; assumed
  T boom_point_y;         ///< a_y [m]; cylinder base pin on the boom, world y from the joint; assumed
  T arm_point_x;          ///< b_x [m]; cylinder rod pin on the arm, arm-frame x; assumed
  T arm_point_y;          ///< b_y [m]; cylinder rod pin on the arm, arm-frame y; assumed
  T arm_cg_x;             ///< c_x [m]; arm + bucket centre of gravity, arm-frame x; assumed
  T arm_cg_y;             ///< c_y [m]; arm + bucket centre of gravity, arm-frame y; assumed
  T arm_mass;             ///< m [kg], > 0; arm + bucket mass; assumed (500-1500 kg class)
  T arm_inertia;          ///< I_J [kg m^2], > m |c|^2; inertia about the joint; assumed
  T cylinder_min_length;  ///< L_0 [m], > 0; pin-to-pin length at x = 0 (fully retracted); assumed
};

/// g [m/s^2]: standard gravity, along -y (report: "gravity vector along negative y-axis"). A constant
/// of nature here, not a parameter.
inline constexpr double kStandardGravity = 9.80665;

inline constexpr ParameterInfo kBoomMechanismParameters[] = {
    {"boom_point_x", "a_x", "m", -2.20, -10.0, 10.0, 1.0, "assumed geometry", "cylinder base pin on the boom, x"},
    {"boom_point_y", "a_y", "m", 0.55, -10.0, 10.0, 1.0, "assumed geometry", "cylinder base pin on the boom, y"},
    {"arm_point_x", "b_x", "m", -0.55, -5.0, 5.0, 0.5, "assumed geometry", "cylinder rod pin on the arm, x (arm frame)"},
    {"arm_point_y", "b_y", "m", 0.05, -5.0, 5.0, 0.5, "assumed geometry", "cylinder rod pin on the arm, y (arm frame)"},
    {"arm_cg_x", "c_x", "m", 1.40, -10.0, 10.0, 1.0, "assumed", "arm + bucket centre of gravity, x (arm frame)"},
    {"arm_cg_y", "c_y", "m", 0.0, -10.0, 10.0, 1.0, "assumed", "arm + bucket centre of gravity, y (arm frame)"},
    {"arm_mass", "m", "kg", 1100.0, 1.0, 1.0e5, 1000.0, "assumed (mid-size excavator arm + bucket)",
     "mass of arm and bucket"},
    {"arm_inertia", "I_J", "kg m^2", 3100.0, 1.0, 1.0e6, 3000.0, "assumed (slender 3.2 m arm about the joint)",
     "moment of inertia of arm and bucket about the joint"},
    {"cylinder_min_length", "L_0", "m", 1.75, 0.1, 10.0, 1.0, "assumed geometry",
     "cylinder pin-to-pin length when fully retracted"},
};

template <typename T>
inline constexpr ParameterFields<BoomMechanismParams<T>, T, 9> kBoomMechanismFields = {
    HYDROID_FIELD(BoomMechanismParams<T>, boom_point_x), HYDROID_FIELD(BoomMechanismParams<T>, boom_point_y),
    HYDROID_FIELD(BoomMechanismParams<T>, arm_point_x),  HYDROID_FIELD(BoomMechanismParams<T>, arm_point_y),
    HYDROID_FIELD(BoomMechanismParams<T>, arm_cg_x),     HYDROID_FIELD(BoomMechanismParams<T>, arm_cg_y),
    HYDROID_FIELD(BoomMechanismParams<T>, arm_mass),     HYDROID_FIELD(BoomMechanismParams<T>, arm_inertia),
    HYDROID_FIELD(BoomMechanismParams<T>, cylinder_min_length)};
static_assert(fields_match_table(kBoomMechanismFields<double>, kBoomMechanismParameters));

/// Cylinder kinematics at a joint state.
template <typename T>
struct CylinderKinematics {
  T length;          ///< L [m], pin-to-pin
  T position;        ///< x = L - L_0 [m], piston position from the retracted stop
  T velocity;        ///< v = dL/dt [m/s], positive extending
  T unit_x, unit_y;  ///< e, unit vector from A to B (direction of the rod force on the arm)
  T lever;           ///< (r_B x e)_z [m] = dL/dtheta: torque per unit cylinder force
  T B_x, B_y;        ///< r_B, world position of the rod pin [m]
};

template <typename T>
BoomMechanismParams<T> boom_mechanism_defaults();

/// Cylinder length, piston position, velocity and lever at joint angle theta [rad], rate omega [rad/s].
template <typename T>
CylinderKinematics<T> cylinder_kinematics(const T& theta, const T& omega, const BoomMechanismParams<T>& p);

/// Joint torque (r_B x F e)_z [N m] of the cylinder force F [N] (positive = extension force).
template <typename T>
T cylinder_joint_torque(const T& theta, const T& F, const BoomMechanismParams<T>& p);

/// Gravity torque about the joint [N m].
template <typename T>
T gravity_joint_torque(const T& theta, const BoomMechanismParams<T>& p);

/// Angular acceleration domega/dt [rad/s^2] under the cylinder force F [N] and gravity.
template <typename T>
T arm_angular_acceleration(const T& theta, const T& F, const BoomMechanismParams<T>& p);

// ----------------------------------------------------------------------------------------------
// Implementation
// ----------------------------------------------------------------------------------------------

template <typename T>
BoomMechanismParams<T> boom_mechanism_defaults() {
  return params_from_defaults(kBoomMechanismFields<T>, kBoomMechanismParameters);
}

template <typename T>
CylinderKinematics<T> cylinder_kinematics(const T& theta, const T& omega, const BoomMechanismParams<T>& p) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T c = cos(theta);
  const T s = sin(theta);
  CylinderKinematics<T> k;
  k.B_x = c * p.arm_point_x - s * p.arm_point_y;
  k.B_y = s * p.arm_point_x + c * p.arm_point_y;
  const T dx = k.B_x - p.boom_point_x;
  const T dy = k.B_y - p.boom_point_y;
  // L > 0 for any valid geometry (A is not on the circle of B); no regularisation needed.
  k.length = sqrt(dx * dx + dy * dy);
  k.unit_x = dx / k.length;
  k.unit_y = dy / k.length;
  k.position = k.length - p.cylinder_min_length;
  k.lever = k.B_x * k.unit_y - k.B_y * k.unit_x;
  // v = e · (omega z x r_B) = e · omega (-B_y, B_x) = omega (r_B x e)_z.
  k.velocity = omega * k.lever;
  return k;
}

template <typename T>
T cylinder_joint_torque(const T& theta, const T& F, const BoomMechanismParams<T>& p) {
  const CylinderKinematics<T> k = cylinder_kinematics(theta, T(0.0), p);
  // (r_B x F e)_z = B_x F e_y - B_y F e_x.
  return k.B_x * (F * k.unit_y) - k.B_y * (F * k.unit_x);
}

template <typename T>
T gravity_joint_torque(const T& theta, const BoomMechanismParams<T>& p) {
  using std::cos;
  using std::sin;
  const T r_gx = cos(theta) * p.arm_cg_x - sin(theta) * p.arm_cg_y;
  // (r_G x (0, -m g))_z = r_G,x (-m g) - r_G,y 0.
  return -p.arm_mass * T(kStandardGravity) * r_gx;
}

template <typename T>
T arm_angular_acceleration(const T& theta, const T& F, const BoomMechanismParams<T>& p) {
  return (cylinder_joint_torque(theta, F, p) + gravity_joint_torque(theta, p)) / p.arm_inertia;
}

}  // namespace hydroid
