// Tests of models/cylinder/symmetric_cylinder.h (paper eqs. (1)-(6)).
#include "models/cylinder/symmetric_cylinder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/support/derivative_check.h"

namespace hydroid {
namespace {

constexpr double kBar = 1e5;
const SymmetricCylinderEffects kNoLeak{false, false, false};

TEST(SymmetricCylinder, LeakageDefaultIsTheDesignValue) {
  const auto p = symmetric_cylinder_defaults<double>();
  // Table 2: "From design value of 5 l/min at 70 bar".
  EXPECT_NEAR(p.leakage_coefficient * 70 * kBar * 60000.0, 5.0, 0.01);
  EXPECT_NEAR(internal_flow(170 * kBar, 100 * kBar, p, {true, false, false}), p.leakage_coefficient * 70 * kBar, 1e-18);
  // Bleed alone at 70 bar: Cb sqrt(70 bar) (1 - 0.25 (1/70)^2 at most).
  EXPECT_NEAR(internal_flow(170 * kBar, 100 * kBar, p, {false, true, false}), p.bleed_coefficient * std::sqrt(70 * kBar),
              1e-4 * p.bleed_coefficient * std::sqrt(70 * kBar));
  EXPECT_DOUBLE_EQ(internal_flow(100 * kBar, 100 * kBar, p), 0.0);
}

// A closed cylinder (q1 = q2 = 0, no leakage): pushing the piston compresses side 1 at B/v1 per unit
// volume and expands side 2 at B/v2; at mid-stroke both are B/V = 2e12 Pa/m^3.
TEST(SymmetricCylinder, ClosedCylinderPressureRisesAtBOverV) {
  const auto p = symmetric_cylinder_defaults<double>();
  const double y_dot = -0.01;  // piston moving into side 1
  const auto d = cylinder_pressure_derivatives(0.0, 0.0, 0.0, y_dot, 100 * kBar, 100 * kBar, p, kNoLeak);
  const double volume_rate = p.piston_area * 0.01;  // m^3/s removed from side 1
  // Volume floor error eps_v^2 / (4 (V - v_min)) = 4e-12 m^3, 6e-9 relative.
  EXPECT_NEAR(d[0], 1.4e9 / 700e-6 * volume_rate, 1e-8 * d[0]);
  EXPECT_NEAR(d[1], -d[0], 1e-8 * d[0]);
  // Off mid-stroke: v1 = V + A yc.
  const double yc = 0.03;
  const auto e = cylinder_pressure_derivatives(1e-3, 0.0, yc, 0.0, 100 * kBar, 100 * kBar, p, kNoLeak);
  EXPECT_NEAR(e[0], 1.4e9 * 1e-3 / (700e-6 + 127e-4 * yc), 1e-8 * e[0]);
  EXPECT_NEAR(e[1], 0.0, 1e-6);
}

TEST(SymmetricCylinder, SteadyStateWithLeakageFlow) {
  const auto p = symmetric_cylinder_defaults<double>();
  const double p1 = 180 * kBar, p2 = 95 * kBar;
  const double q_l = internal_flow(physical_pressure(p1, p), physical_pressure(p2, p), p);
  const auto d = cylinder_pressure_derivatives(q_l + p.piston_area * 0.2, q_l + p.piston_area * 0.2, 0.01, 0.2, p1, p2, p);
  // Round-off: B/v * 1e-16 * (2.5e-3 m^3/s) ~ 5e-7 Pa/s.
  EXPECT_NEAR(d[0], 0.0, 1e-4);
  EXPECT_NEAR(d[1], 0.0, 1e-4);
  EXPECT_DOUBLE_EQ(hydraulic_force(p1, p2, p, kNoLeak), (p1 - p2) * 127e-4);  // eq. (6), no floor
  EXPECT_NEAR(hydraulic_force(p1, p2, p), 85 * kBar * 127e-4, 1.0);  // 107.95 kN; floor error < 1 Pa * A
}

TEST(SymmetricCylinder, VolumesAndFloors) {
  const auto p = symmetric_cylinder_defaults<double>();
  const auto v = chamber_volumes(0.02, p);
  // Floor error eps_v^2 / (4 (v - v_min)): 2.8e-12 m^3 (side 1), 6.6e-12 m^3 (side 2).
  EXPECT_NEAR(v[0], 700e-6 + 127e-4 * 0.02, 5e-12);
  EXPECT_NEAR(v[1], 700e-6 - 127e-4 * 0.02, 1e-11);
  const auto w = chamber_volumes(0.06, p);  // beyond the stroke (V/A = 55 mm): floored
  EXPECT_GE(w[1], p.minimum_volume);
  EXPECT_NEAR(w[1], p.minimum_volume, 1e-10);  // eps_v^2 / (4 * 2.8e-4 m^3) = 9e-12 m^3
  EXPECT_NEAR(hydraulic_stiffness(p), 2 * 1.4e9 * 127e-4 * 127e-4 / 700e-6, 1.0);  // 6.45e8 N/m (A23)
  // Cavitation floor: states below p_c give physical pressures >= p_c, above it the identity.
  EXPECT_GE(physical_pressure(-50 * kBar, p), 0.0);
  EXPECT_LT(physical_pressure(-50 * kBar, p), 0.06);  // eps_p^2 / (4 * 50 bar) = 0.05 Pa
  EXPECT_NEAR(physical_pressure(100 * kBar, p), 100 * kBar, 0.05);  // eps_p^2 / (4 * 100 bar) = 0.025 Pa
  EXPECT_EQ(physical_pressure(-50 * kBar, p, kNoLeak), -50 * kBar);
}

TEST(SymmetricCylinder, DerivativesMatchFiniteDifferencesOnGrid) {
  const auto p0 = symmetric_cylinder_defaults<double>();
  int cases = 0;
  for (int mask = 0; mask < 8; ++mask) {
    const SymmetricCylinderEffects e{bool(mask & 1), bool(mask & 2), bool(mask & 4)};
    for (double yc : {-0.05, 0.0, 0.03}) {
      for (double p1 : {-2 * kBar, 0.0, 5 * kBar, 150 * kBar}) {
        for (double p2 : {0.0, 5 * kBar, 150 * kBar, 150 * kBar + 1.0}) {
          auto f = [&](const auto* in, auto* out) {
            using T = std::remove_const_t<std::remove_pointer_t<decltype(in)>>;
            SymmetricCylinderParams<T> p{in[6], in[7], in[8], in[9], in[10], T(p0.minimum_volume),
                                         T(p0.cavitation_pressure)};
            const auto d = cylinder_pressure_derivatives(in[0], in[1], in[2], in[3], in[4], in[5], p, e);
            out[0] = d[0];
            out[1] = d[1];
            out[2] = hydraulic_force(in[4], in[5], p, e);
          };
          // Smooth everywhere (floors of width 1e4 Pa and 1e-6 m^3 >> FD steps 10 Pa, 1e-11 m^3).
          testing::expect_derivatives_match<11>(
              f, {2e-3, 1.5e-3, yc, 0.1, p1, p2, p0.piston_area, p0.half_volume, p0.bulk_modulus,
                  p0.leakage_coefficient, p0.bleed_coefficient},
              {1e-3, 1e-3, 0.01, 0.1, 1e7, 1e7, 0.01, 1e-3, 1e9, 1e-11, 1e-7}, 3,
              "mask " + std::to_string(mask) + " yc " + std::to_string(yc) + " p1 " + std::to_string(p1) + " p2 " +
                  std::to_string(p2),
              1e-5);
          ++cases;
        }
      }
    }
  }
  EXPECT_EQ(cases, 8 * 3 * 16);
}

}  // namespace
}  // namespace hydroid
