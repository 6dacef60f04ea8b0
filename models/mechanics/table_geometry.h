#pragma once
// Geometry and rigid-body dynamics of the six-axis shaking table: joint coordinates (paper Table 2),
// actuator Jacobian (eq. 38), mass matrix (eq. 39) and the linearised mechanics of Sec. 3.4
// (eqs. (34)-(37)). Seven actuators: four vertical (1-4), two along x (5, 6), one along y (7).
//
// Schematic (plan view, origin at the centre of the table top, z up; o = vertical actuator,
// arrows = horizontal actuators with the direction in which EXTENSION pushes the table):
//
//                  y
//        4 o-------^-------o 3          6 at (0.45, +2.8): ground joint at x = 1.75, pushes -x
//          |       |       |  <--6      5 at (0.45, -2.8): ground joint at x = 1.75, pushes -x
//          |       +-------|--> x       7 at (0, -2.8):    ground joint at y = -3.93, pushes +y
//          |               |  <--5      1 (-Lv,-Lv), 2 (+Lv,-Lv), 3 (+Lv,+Lv), 4 (-Lv,+Lv): push +z
//        1 o-------^-------o 2
//                  7
//
// Ordering of joints 1-4 and 5/6 (Table 2 gives them as "+-"): chosen so that the Jacobian computed
// from the coordinates reproduces the rows of eq. (38) exactly.
//
// Governing equations (table pose y~ = [yx yy yz jx jy jz]^T about a reference point c, small angles;
// f~ = [fx fy fz mx my mz]^T about c; ft, yt = actuator forces and displacements at the table joints):
//   f~ = J^T ft                  (34)
//   y~'' = M^-1 f~               (35)  the paper writes "y~'' = M f~"; with M of eq. (39) holding masses
//                                      and inertias this must be M^-1 (Newton: M y~'' = f~)
//   yt = J y~                    (36)
//   yt = (1/s^2) J M^-1 J^T ft   (37)  (same correction)
//   J row i = [u_i^T, (r_i x u_i)^T],  u_i = unit vector ground -> table joint, r_i = table joint - c.
//   Eq. (38) (Lv = 1.75 m, Lh = 2.8 m):
//     [0 0 1 -Lv  Lv 0; 0 0 1 -Lv -Lv 0; 0 0 1 Lv -Lv 0; 0 0 1 Lv Lv 0; -1 0 0 0 0 -Lh; -1 0 0 0 0 Lh;
//      0 1 0 0 0 0]
//   (the last row is garbled in the extracted text; [0 1 0 0 0 0] follows from joint 7's coordinates).
//   M = diag(Mt, Mt, Mt) (+) I  (39), I the inertia tensor about c; Table 2 gives the principal moments
//   [71 48 97] 10^3 kg m^2 (products taken as 0) and the centroid [0, 0, -0.25] m.
// Claim checked by the tests: with c at the centroid, J from the coordinates equals eq. (38) exactly
// (the horizontal actuators lie in the centroid's plane z = -0.25, so their r x u has no jx/jy part);
// about the table-top origin, rows 5-7 gain 0.25 m moment arms (jy for 5, 6; jx for 7).
// Large motion: actuator_lengths() gives the exact joint-to-joint lengths for a finite pose
// (x-y-z rotation R = Rz(jz) Ry(jy) Rx(jx) about c); its derivative at the zero pose is J.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>

#include "models/core/parameter_fields.h"

namespace hydroid {

inline constexpr std::size_t kTableActuators = 7;

/// Table 2 joint coordinates [m], origin at the centre of the table top; actuator order 1..7.
inline constexpr double kTableJoints[kTableActuators][3] = {
    {-1.75, -1.75, -1.31}, {1.75, -1.75, -1.31}, {1.75, 1.75, -1.31}, {-1.75, 1.75, -1.31},
    {0.45, -2.8, -0.25},   {0.45, 2.8, -0.25},   {0.0, -2.8, -0.25}};
inline constexpr double kGroundJoints[kTableActuators][3] = {
    {-1.75, -1.75, -2.4}, {1.75, -1.75, -2.4}, {1.75, 1.75, -2.4}, {-1.75, 1.75, -2.4},
    {1.75, -2.8, -0.25},  {1.75, 2.8, -0.25},  {0.0, -3.93, -0.25}};

/// Table rigid-body parameters (SI). Field order = kTableParameters.
template <typename T>
struct TableParams {
  T mass;              ///< Mt [kg], > 0; table + specimen; paper Table 2 (23 t)
  T inertia_xx;        ///< Ixx [kg m^2], > 0; about the centroid; Table 2
  T inertia_yy;        ///< Iyy [kg m^2], > 0; Table 2
  T inertia_zz;        ///< Izz [kg m^2], > 0; Table 2
  T centroid_z;        ///< z of the centroid [m]; Table 2 (-0.25; x = y = 0)
  T vertical_spacing;  ///< Lv [m], > 0; half spacing of the vertical actuators; Table 2, eq. (38)
  T horizontal_spacing;///< Lh [m], > 0; half spacing of the x actuators; Table 2, eq. (38)
};

inline constexpr ParameterInfo kTableParameters[] = {
    {"mass", "Mt", "kg", 23000.0, 1000.0, 1e6, 23000.0, "paper Table 2", "table and specimen mass"},
    {"inertia_xx", "Ixx", "kg m^2", 71e3, 1e2, 1e7, 71e3, "paper Table 2", "roll moment of inertia"},
    {"inertia_yy", "Iyy", "kg m^2", 48e3, 1e2, 1e7, 48e3, "paper Table 2", "pitch moment of inertia"},
    {"inertia_zz", "Izz", "kg m^2", 97e3, 1e2, 1e7, 97e3, "paper Table 2", "yaw moment of inertia"},
    {"centroid_z", "z_c", "m", -0.25, -3.0, 3.0, 0.25, "paper Table 2", "height of the centroid"},
    {"vertical_spacing", "Lv", "m", 1.75, 0.1, 10.0, 1.75, "paper Table 2, eq. (38)", "vertical actuator half spacing"},
    {"horizontal_spacing", "Lh", "m", 2.8, 0.1, 10.0, 2.8, "paper Table 2, eq. (38)", "x actuator half spacing"},
};

template <typename T>
inline constexpr ParameterFields<TableParams<T>, T, 7> kTableFields = {
    HYDROID_FIELD(TableParams<T>, mass), HYDROID_FIELD(TableParams<T>, inertia_xx),
    HYDROID_FIELD(TableParams<T>, inertia_yy), HYDROID_FIELD(TableParams<T>, inertia_zz),
    HYDROID_FIELD(TableParams<T>, centroid_z), HYDROID_FIELD(TableParams<T>, vertical_spacing),
    HYDROID_FIELD(TableParams<T>, horizontal_spacing)};
static_assert(fields_match_table(kTableFields<double>, kTableParameters));

template <typename T>
using TableJacobian = Eigen::Matrix<T, 7, 6>;
template <typename T>
using Matrix6 = Eigen::Matrix<T, 6, 6>;
template <typename T>
using Vector6 = Eigen::Matrix<T, 6, 1>;
template <typename T>
using Vector7 = Eigen::Matrix<T, 7, 1>;

template <typename T>
TableParams<T> table_defaults();

/// Eq. (38).
template <typename T>
TableJacobian<T> table_jacobian_eq38(const T& Lv, const T& Lh);

/// J from the joint coordinates (unit vectors and moment arms) about the reference point c.
template <typename T>
TableJacobian<T> table_jacobian_from_joints(const Eigen::Matrix<T, 3, 1>& reference_point);

/// Eq. (39) with a diagonal inertia tensor, about the centroid.
template <typename T>
Matrix6<T> table_mass_matrix(const TableParams<T>& p);

/// Eqs. (34)-(35): table pose acceleration y~'' = M^-1 J^T ft.
template <typename T>
Vector6<T> table_acceleration(const Vector7<T>& ft, const TableJacobian<T>& J, const TableParams<T>& p);

/// Eq. (36): actuator displacements (or velocities, accelerations) yt = J y~.
template <typename T>
Vector7<T> actuator_displacements(const Vector6<T>& pose, const TableJacobian<T>& J);

/// Exact actuator lengths (ground joint to table joint) for a finite pose about c [m].
template <typename T>
Vector7<T> actuator_lengths(const Vector6<T>& pose, const Eigen::Matrix<T, 3, 1>& reference_point);

// ---------------------------------------------------------------------------------------------------
// Implementation

template <typename T>
TableParams<T> table_defaults() {
  return params_from_defaults(kTableFields<T>, kTableParameters);
}

template <typename T>
TableJacobian<T> table_jacobian_eq38(const T& Lv, const T& Lh) {
  TableJacobian<T> J = TableJacobian<T>::Zero();
  const T one(1.0);
  J.row(0) << T(0.0), T(0.0), one, -Lv, Lv, T(0.0);
  J.row(1) << T(0.0), T(0.0), one, -Lv, -Lv, T(0.0);
  J.row(2) << T(0.0), T(0.0), one, Lv, -Lv, T(0.0);
  J.row(3) << T(0.0), T(0.0), one, Lv, Lv, T(0.0);
  J.row(4) << -one, T(0.0), T(0.0), T(0.0), T(0.0), -Lh;
  J.row(5) << -one, T(0.0), T(0.0), T(0.0), T(0.0), Lh;
  J.row(6) << T(0.0), one, T(0.0), T(0.0), T(0.0), T(0.0);
  return J;
}

template <typename T>
TableJacobian<T> table_jacobian_from_joints(const Eigen::Matrix<T, 3, 1>& c) {
  using std::sqrt;
  TableJacobian<T> J;
  for (std::size_t i = 0; i < kTableActuators; ++i) {
    Eigen::Matrix<T, 3, 1> a, g;
    for (int k = 0; k < 3; ++k) {
      a(k) = T(kTableJoints[i][k]);
      g(k) = T(kGroundJoints[i][k]);
    }
    const Eigen::Matrix<T, 3, 1> d = a - g;
    const Eigen::Matrix<T, 3, 1> u = d / sqrt(d.squaredNorm());
    const Eigen::Matrix<T, 3, 1> r = a - c;
    J.row(i).template head<3>() = u.transpose();
    J(i, 3) = r(1) * u(2) - r(2) * u(1);  // r x u
    J(i, 4) = r(2) * u(0) - r(0) * u(2);
    J(i, 5) = r(0) * u(1) - r(1) * u(0);
  }
  return J;
}

template <typename T>
Matrix6<T> table_mass_matrix(const TableParams<T>& p) {
  Matrix6<T> M = Matrix6<T>::Zero();
  M(0, 0) = M(1, 1) = M(2, 2) = p.mass;
  M(3, 3) = p.inertia_xx;
  M(4, 4) = p.inertia_yy;
  M(5, 5) = p.inertia_zz;
  return M;
}

template <typename T>
Vector6<T> table_acceleration(const Vector7<T>& ft, const TableJacobian<T>& J, const TableParams<T>& p) {
  const Vector6<T> f = J.transpose() * ft;  // eq. (34)
  Vector6<T> a;                             // eq. (35), M diagonal: M^-1 f elementwise
  a << f(0) / p.mass, f(1) / p.mass, f(2) / p.mass, f(3) / p.inertia_xx, f(4) / p.inertia_yy, f(5) / p.inertia_zz;
  return a;
}

template <typename T>
Vector7<T> actuator_displacements(const Vector6<T>& pose, const TableJacobian<T>& J) {
  return J * pose;  // eq. (36)
}

template <typename T>
Vector7<T> actuator_lengths(const Vector6<T>& pose, const Eigen::Matrix<T, 3, 1>& c) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T cx = cos(pose(3)), sx = sin(pose(3)), cy = cos(pose(4)), sy = sin(pose(4)), cz = cos(pose(5)),
          sz = sin(pose(5));
  Eigen::Matrix<T, 3, 3> Rx, Ry, Rz;
  Rx << T(1.0), T(0.0), T(0.0), T(0.0), cx, -sx, T(0.0), sx, cx;
  Ry << cy, T(0.0), sy, T(0.0), T(1.0), T(0.0), -sy, T(0.0), cy;
  Rz << cz, -sz, T(0.0), sz, cz, T(0.0), T(0.0), T(0.0), T(1.0);
  const Eigen::Matrix<T, 3, 3> R = Rz * Ry * Rx;
  const Eigen::Matrix<T, 3, 1> shift = pose.template head<3>();
  Vector7<T> L;
  for (std::size_t i = 0; i < kTableActuators; ++i) {
    Eigen::Matrix<T, 3, 1> a, g;
    for (int k = 0; k < 3; ++k) {
      a(k) = T(kTableJoints[i][k]);
      g(k) = T(kGroundJoints[i][k]);
    }
    const Eigen::Matrix<T, 3, 1> moved = c + shift + R * (a - c);
    L(i) = sqrt((moved - g).squaredNorm());
  }
  return L;
}

}  // namespace hydroid
