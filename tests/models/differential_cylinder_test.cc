// Tests of models/cylinder/differential_cylinder.h.

#include "models/cylinder/differential_cylinder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/support/derivative_check.h"

namespace hydroid {
namespace {

TEST(DifferentialCylinder, DefaultAreasAreBore100Rod60) {
  const auto p = differential_cylinder_defaults<double>();
  EXPECT_NEAR(p.area_A, M_PI / 4.0 * 0.1 * 0.1, 1e-6);
  EXPECT_NEAR(p.area_B, M_PI / 4.0 * (0.1 * 0.1 - 0.06 * 0.06), 1e-6);
  for (const auto& row : kDifferentialCylinderParameters) {
    EXPECT_LE(row.lower, row.default_value) << row.name;
    EXPECT_GE(row.upper, row.default_value) << row.name;
    EXPECT_GT(row.scale, 0.0) << row.name;
  }
}

TEST(DifferentialCylinder, VolumesForceAndPressureRatesByHand) {
  const auto p = differential_cylinder_defaults<double>();
  const auto v0 = chamber_volumes(0.0, p);
  EXPECT_DOUBLE_EQ(v0.V_A, 5e-4);
  EXPECT_NEAR(v0.V_B, 5e-4 + 5.027e-3, 1e-15);
  const auto v1 = chamber_volumes(0.4, p);
  EXPECT_NEAR(v1.V_A, 5e-4 + 7.854e-3 * 0.4, 1e-15);
  EXPECT_NEAR(v1.V_B, 5e-4 + 5.027e-3 * 0.6, 1e-15);
  // F = 10 MPa · A_A - 5 MPa · A_B = 78540 - 25135 = 53405 N.
  EXPECT_NEAR(hydraulic_force(10e6, 5e6, p), 53405.0, 1e-6);
  // Pressure build-up at rest, leakage off: dp_A/dt = B/V_A q_A.
  const DifferentialCylinderEffects tight{false};
  const double q = 1e-4;
  const auto r = chamber_pressure_rates(0.4, 0.0, 5e6, 5e6, q, -q, p, tight);
  EXPECT_NEAR(r.dp_A, 1.4e9 / v1.V_A * q, 1e-3);
  EXPECT_NEAR(r.dp_B, -1.4e9 / v1.V_B * q, 1e-3);
  // Flow matching the motion (q_A = A_A v, q_B = -A_B v) keeps both pressures constant.
  const double v = 0.05;
  const auto s = chamber_pressure_rates(0.4, v, 8e6, 3e6, p.area_A * v, -p.area_B * v, p, tight);
  EXPECT_NEAR(s.dp_A, 0.0, 1e-6);
  EXPECT_NEAR(s.dp_B, 0.0, 1e-6);
}

TEST(DifferentialCylinder, InternalLeakage) {
  const auto p = differential_cylinder_defaults<double>();
  // 100 bar across the piston: q_L = 1e-13 · 1e7 = 1e-6 m^3/s (0.06 L/min) from A to B.
  EXPECT_NEAR(internal_leakage_flow(12e6, 2e6, p), 1e-6, 1e-18);
  EXPECT_EQ(internal_leakage_flow(12e6, 2e6, p, DifferentialCylinderEffects{false}), 0.0);
  // Blocked ports at rest: A loses exactly what B gains (volume-weighted rates).
  const auto r = chamber_pressure_rates(0.3, 0.0, 12e6, 2e6, 0.0, 0.0, p);
  const auto vol = chamber_volumes(0.3, p);
  EXPECT_NEAR(r.dp_A * vol.V_A, -r.dp_B * vol.V_B, 1e-9);
  EXPECT_NEAR(r.dp_A, -1.4e9 / vol.V_A * 1e-6, 1e-6);
}

TEST(DifferentialCylinder, EndStops) {
  const auto p = differential_cylinder_defaults<double>();
  ASSERT_DOUBLE_EQ(DifferentialCylinderSmoothing{}.end_stop_width, 1e-6);
  // Inside the stroke, 1 mm from a stop: spring part k w^2/(4d) = 1e9 · 1e-12 / 4e-3 = 0.25 N.
  EXPECT_NEAR(end_stop_force(0.5, 0.0, p), 0.0, 1e-3);
  EXPECT_NEAR(end_stop_force(p.stroke - 1e-3, 0.0, p), -0.25, 1e-3);
  EXPECT_NEAR(end_stop_force(1e-3, 0.0, p), 0.25, 1e-3);
  // Leaving contact at 0.1 m/s, 1 mm off the stop: damping weight (w/4d)^2 = 6.25e-8: 0.02 N.
  EXPECT_NEAR(end_stop_force(p.stroke - 1e-3, -0.1, p), -0.25 + 3e6 * 6.25e-8 * 0.1, 1e-3);
  // 1 mm beyond the extended stop: F = -k (d + w^2/(4d)) = -1e6 N - 0.25 N; with v = 0.1 m/s the
  // damping adds -c g v, g = 1/(1 + (w/d)^2) = 1 - 1e-6.
  EXPECT_NEAR(end_stop_force(p.stroke + 1e-3, 0.0, p), -1.0e6, 0.3);
  EXPECT_NEAR(end_stop_force(p.stroke + 1e-3, 0.1, p), -1.0e6 - 3e6 * 0.1, 0.6);
  // Beyond the retracted stop the force pushes out (positive), damping opposes v.
  EXPECT_NEAR(end_stop_force(-1e-3, 0.0, p), 1.0e6, 0.3);
  EXPECT_NEAR(end_stop_force(-1e-3, -0.1, p), 1.0e6 + 3e6 * 0.1, 0.6);
  // Static equilibrium with a 50 kN load against the stop: penetration 50 um = F/k
  // (smoothing adds k w^2/(4·5e-5) = 5 N).
  EXPECT_NEAR(end_stop_force(p.stroke + 5e-5, 0.0, p), -5e4, 5.1);
  // Exactly at the stop: k w / 2 = 500 N (the stated deviation).
  EXPECT_NEAR(end_stop_force(p.stroke, 0.0, p), -500.0, 1e-3);  // + 2.5e-4 N from the far stop
  // Monotone spring part.
  double prev = end_stop_force(-2e-5, 0.0, p);
  for (double x = -2e-5; x <= p.stroke + 2e-5; x += 1e-6) {
    const double f = end_stop_force(x, 0.0, p);
    EXPECT_LE(f, prev + 1e-9) << x;
    prev = f;
    if (x > 1e-4 && x < p.stroke - 1e-4) x = p.stroke - 1e-4;  // skip the free middle
  }
}

// Grid over physically valid states and parameters, including v = 0, dp = 0 and the stop bands.
// The end-stop force is checked only within 1e-4 m of a stop: farther away it is ~k w^2/(4d) < 1e-3 N
// and its smooth_positive value is dominated by rounding (x + sqrt(x^2 + w^2) cancels), so a relative
// derivative check there compares rounding noise; it is asserted tiny and finite instead.
TEST(DifferentialCylinder, DerivativesMatchFiniteDifferencesOnGrid) {
  auto chambers = [](const auto* in, auto* out) {
    using T = std::decay_t<decltype(in[0])>;
    DifferentialCylinderParams<T> q{in[6], in[7], in[8], in[9], in[10], in[11], in[12], in[13], in[14]};  // w = 1e-6 m
    const auto r = chamber_pressure_rates(in[0], in[1], in[2], in[3], in[4], in[5], q);
    out[0] = r.dp_A;
    out[1] = r.dp_B;
    out[2] = hydraulic_force(in[2], in[3], q);
  };
  auto stops = [](const auto* in, auto* out) {
    using T = std::decay_t<decltype(in[0])>;
    DifferentialCylinderParams<T> q{in[6], in[7], in[8], in[9], in[10], in[11], in[12], in[13], in[14]};  // w = 1e-6 m
    out[0] = end_stop_force(in[0], in[1], q);
  };
  for (double x : {-2e-6, 0.0, 1e-6, 3e-5, 0.3, 0.99997, 0.999999, 1.0, 1.000002}) {
    for (double v : {-0.2, 0.0, 1e-4, 0.3}) {
      for (auto pr : {std::array<double, 2>{1e5, 1e5}, std::array<double, 2>{12e6, 4e6}, std::array<double, 2>{3e6, 3e6}}) {
        const std::array<double, 15> in{x, v, pr[0], pr[1], 2e-4, -1e-4, 7.854e-3, 5.027e-3, 1.0,
                                        5e-4, 5e-4, 1.4e9, 1e-13, 1e9, 3e6};
        // x and stroke: FD step 1e-10 m. Truncation error ~(h/w)^2 = 1e-8 relative (w = 1e-6 m), rounding of
        // x ~ 1 m to its ulp 2.2e-16 m is 2e-6 of the step: both below the 1e-5 tolerance.
        const std::array<double, 15> scale{1e-4, 1e-2, 1e5, 1e5, 1e-4, 1e-4, 1e-3, 1e-3, 1e-4,
                                           1e-4, 1e-4, 1e9, 1e-13, 1e9, 1e6};
        const std::string what = "x=" + std::to_string(x) + " v=" + std::to_string(v);
        hydroid::testing::expect_derivatives_match<15>(chambers, in, scale, 3, what);
        if (x < 1e-4 || x > 1.0 - 1e-4) {
          hydroid::testing::expect_derivatives_match<15>(stops, in, scale, 1, "stop " + what);
        } else {
          ceres::Jet<double, 1> xj(x, 0);
          DifferentialCylinderParams<ceres::Jet<double, 1>> q{};
          const auto pd = differential_cylinder_defaults<double>();
          q.stroke = ceres::Jet<double, 1>(pd.stroke);
          q.end_stop_stiffness = ceres::Jet<double, 1>(pd.end_stop_stiffness);
          q.end_stop_damping = ceres::Jet<double, 1>(pd.end_stop_damping);
          const auto f = end_stop_force(xj, ceres::Jet<double, 1>(v), q);
          EXPECT_LT(std::abs(f.a), 1e-2) << what;
          EXPECT_TRUE(std::isfinite(f.v[0])) << what;
          EXPECT_LT(std::abs(f.v[0]), 1e3) << what;  // << k = 1e9 N/m: effectively free
        }
      }
    }
  }
}

}  // namespace
}  // namespace hydroid
