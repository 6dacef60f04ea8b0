// Tests of models/mechanics/table_geometry.h (paper Table 2, eqs. (34)-(39)).
#include "models/mechanics/table_geometry.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

namespace hydroid {
namespace {

using Vec3 = Eigen::Matrix<double, 3, 1>;

TEST(TableGeometry, JacobianFromJointsEqualsEq38AboutTheCentroid) {
  const auto p = table_defaults<double>();
  const auto J38 = table_jacobian_eq38(p.vertical_spacing, p.horizontal_spacing);
  const auto J = table_jacobian_from_joints<double>(Vec3(0, 0, p.centroid_z));
  // Exact claim of the paper's simplified J (see header): equal to round-off.
  EXPECT_LT((J - J38).cwiseAbs().maxCoeff(), 1e-12) << "\n" << J << "\n\n" << J38;
}

TEST(TableGeometry, AboutTheTableTopOriginHorizontalRowsGainMomentArms) {
  const auto p = table_defaults<double>();
  const auto J38 = table_jacobian_eq38(p.vertical_spacing, p.horizontal_spacing);
  const auto J = table_jacobian_from_joints<double>(Vec3(0, 0, 0));
  auto D = (J - J38).eval();
  // Rows 5, 6 (u = -x, r_z = -0.25): r x u has y component r_z u_x = 0.25; row 7 (u = +y): x component
  // -r_z u_y = 0.25. Everything else unchanged.
  EXPECT_NEAR(D(4, 4), 0.25, 1e-12);
  EXPECT_NEAR(D(5, 4), 0.25, 1e-12);
  EXPECT_NEAR(D(6, 3), 0.25, 1e-12);
  D(4, 4) = D(5, 4) = D(6, 3) = 0.0;
  EXPECT_LT(D.cwiseAbs().maxCoeff(), 1e-12);
}

// The exact lengths' derivative at the zero pose is J (Jets through actuator_lengths).
TEST(TableGeometry, LengthDerivativeIsTheJacobian) {
  using Jet = ceres::Jet<double, 6>;
  const auto p = table_defaults<double>();
  Vector6<Jet> pose;
  for (int i = 0; i < 6; ++i) pose(i) = Jet(0.0, i);
  const Eigen::Matrix<Jet, 3, 1> c(Jet(0.0), Jet(0.0), Jet(p.centroid_z));
  const Vector7<Jet> L = actuator_lengths(pose, c);
  const auto J38 = table_jacobian_eq38(p.vertical_spacing, p.horizontal_spacing);
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 6; ++j) EXPECT_NEAR(L(i).v[j], J38(i, j), 1e-12) << i << "," << j;
  // Nominal lengths: vertical 1.09 m, x actuators 1.30 m, y actuator 1.13 m.
  EXPECT_NEAR(L(0).a, 1.09, 1e-12);
  EXPECT_NEAR(L(4).a, 1.30, 1e-12);
  EXPECT_NEAR(L(6).a, 1.13, 1e-12);
  // Geometric nonlinearity: a 40 mm x stroke changes the y actuator's length only to second order,
  // by sqrt(1.13^2 + 0.04^2) - 1.13 = 0.708 mm, which the linear J misses.
  Vector6<double> big = Vector6<double>::Zero();
  big(0) = 0.04;
  const auto Lb = actuator_lengths<double>(big, Vec3(0, 0, p.centroid_z));
  EXPECT_NEAR(Lb(6) - 1.13, std::sqrt(1.13 * 1.13 + 0.04 * 0.04) - 1.13, 1e-12);
  EXPECT_NEAR(Lb(4) - 1.30, -0.04, 1e-12);
}

TEST(TableGeometry, MassMatrixAndAccelerations) {
  const auto p = table_defaults<double>();
  const auto M = table_mass_matrix(p);
  EXPECT_DOUBLE_EQ(M(0, 0), 23000.0);
  EXPECT_DOUBLE_EQ(M(4, 4), 48e3);
  EXPECT_DOUBLE_EQ(M.trace(), 3 * 23000.0 + 71e3 + 48e3 + 97e3);
  const auto J = table_jacobian_eq38(p.vertical_spacing, p.horizontal_spacing);
  // x actuators 5 and 6 each pushing 10 kN: fx = -20 kN, no yaw moment; acceleration -20e3/23e3.
  Vector7<double> ft = Vector7<double>::Zero();
  ft(4) = ft(5) = 1e4;
  const auto a = table_acceleration(ft, J, p);
  EXPECT_NEAR(a(0), -2e4 / 23000.0, 1e-12);
  EXPECT_NEAR(a(5), 0.0, 1e-12);
  // Each x actuator sees an effective mass Mt/2 (the default table_mass_share of the single actuator).
  const auto yt_ddot = actuator_displacements(a, J);
  EXPECT_NEAR(ft(4) / yt_ddot(4), 11500.0, 1e-9);
  // Vertical 1 alone, 10 kN: heave 1e4/Mt, roll -Lv 1e4/Ixx, pitch Lv 1e4/Iyy (eq. 34 with row 1).
  ft.setZero();
  ft(0) = 1e4;
  const auto b = table_acceleration(ft, J, p);
  EXPECT_NEAR(b(2), 1e4 / 23000.0, 1e-12);
  EXPECT_NEAR(b(3), -1.75e4 / 71e3, 1e-12);
  EXPECT_NEAR(b(4), 1.75e4 / 48e3, 1e-12);
}

}  // namespace
}  // namespace hydroid
