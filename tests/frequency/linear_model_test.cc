// The appendix relations (models/linear/actuator_appendix.h) against direct evaluations of the
// paper's equations with std::complex and against a state-space model built from the component
// equations: the corrected sign of (A32), the restored square root of (A21)/(A24), the rebuilt
// least-squares rows (A15) and (A38) (exact model FRFs satisfy them to round-off), Jet derivatives.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <complex>
#include <type_traits>

#include "models/linear/actuator_appendix.h"
#include "models/numerics/smooth.h"
#include "tests/frequency/actuator_simulation.h"
#include "tests/support/derivative_check.h"

namespace hydroid {
namespace {

using C = std::complex<double>;
using linear::ComplexPair;

C to_std(const ComplexPair<double>& z) { return {z.re, z.im}; }

/// Round-off tolerance for responses evaluated two ways: a few hundred ulps of double.
constexpr double kRoundOff = 1e-12;

const double kFrequencies[] = {0.3, 2.0, 17.0, 38.0, 54.0, 94.0, 150.0, 400.0};  // Hz, through all resonances

TEST(LinearModel, ValveResponseKnownValues) {
  const linear::ValveDynamicsParams<double> v{2.0 * M_PI * 90.0, 0.7, 2e-3};
  const C at_wn = to_std(linear::valve_response(v.natural_frequency, v));
  EXPECT_NEAR(std::abs(at_wn), 1.0 / (2.0 * 0.7), kRoundOff);
  EXPECT_NEAR(std::arg(at_wn * std::polar(1.0, v.natural_frequency * v.delay)), -M_PI / 2.0, kRoundOff);
  const C dc = to_std(linear::valve_response(1e-9, v));
  EXPECT_NEAR(std::abs(dc - 1.0), 0.0, 1e-9);
  // eq. (17) directly
  for (double f : kFrequencies) {
    const double w = 2.0 * M_PI * f;
    const C s(0.0, w);
    const C direct = std::exp(-s * v.delay) / (s * s / (v.natural_frequency * v.natural_frequency) +
                                              2.0 * v.damping_ratio * s / v.natural_frequency + 1.0);
    EXPECT_NEAR(std::abs(to_std(linear::valve_response(w, v)) - direct), 0.0, kRoundOff * std::abs(direct)) << f;
  }
}

TEST(LinearModel, MechanicalResponsesMatchAppendixEquations) {
  const auto t = testing::table2_truth();
  const auto& m = t.mechanics;
  const double tau = linear::damping_time_constant(m);
  EXPECT_NEAR(m.mount_damping / m.mount_stiffness, tau, 1e-15);  // truth satisfies (A12)
  for (double f : kFrequencies) {
    const double w = 2.0 * M_PI * f;
    const C s(0.0, w);
    const C zm = m.mount_damping * s + m.mount_stiffness, zp = m.pushrod_damping * s + m.pushrod_stiffness;
    const double mt = m.table_mass;
    // (A8) solved for ÿa/yc
    const C g_a8 = s * s * (1.0 + mt * s * s / zp) / (1.0 + mt * s * s / zm + mt * s * s / zp);
    // (A31)
    const C f_a31 = mt * s * s * (tau * s + 1.0) /
                    ((1.0 / m.mount_stiffness + 1.0 / m.pushrod_stiffness) * mt * s * s + tau * s + 1.0);
    const C g = to_std(linear::piston_acceleration_response(w, m));
    const C fr = to_std(linear::table_force_response(w, m));
    EXPECT_NEAR(std::abs(g - g_a8), 0.0, kRoundOff * std::abs(g_a8)) << f;
    EXPECT_NEAR(std::abs(fr - f_a31), 0.0, kRoundOff * std::abs(f_a31)) << f;

    // The state-space model's ÿa/yc is G as well (independent derivation from A1-A5).
    const auto ss = testing::state_space_response(t, w);
    EXPECT_NEAR(std::abs(ss.accel / ss.yc - g), 0.0, 1e-9 * std::abs(g)) << f;
  }
}

TEST(LinearModel, MechanicalLsRowsHoldForExactResponse) {
  // (A15) rebuilt from (A13): with the exact G the residual rhs - M [a b c] vanishes.
  const auto m = testing::table2_truth().mechanics;
  const auto k = linear::mechanical_coefficients(m);
  for (double f : kFrequencies) {
    const double w = 2.0 * M_PI * f;
    const C g = to_std(linear::piston_acceleration_response(w, m));
    const auto r = linear::mechanical_ls_rows(w, g.real(), g.imag());
    for (int i = 0; i < 2; ++i) {
      const double lhs = r.m[i][0] * k.a + r.m[i][1] * k.b + r.m[i][2] * k.c;
      // Round-off scale: the rows contain w^2 + gr, which cancels at low frequency (G -> -w^2); its
      // absolute error is eps·w^2, so each term is scaled with w^2 in place of w^2 + gr.
      const double w2 = w * w;
      const double scale = std::abs(w2 * g.real() * k.a) + std::abs(w * std::abs(g) * k.b) +
                           (w2 + std::abs(g)) * k.c + w2 * (w2 + std::abs(g));
      EXPECT_NEAR(lhs, r.rhs[i], kRoundOff * scale) << "row " << i << " at " << f << " Hz";
    }
  }
  // Inverse mapping a, b, c -> Km, Kp, Cp, Cm (A12-A13) round-trips.
  const auto back = linear::mechanical_from_coefficients(k, m.table_mass);
  EXPECT_NEAR(back.mount_stiffness, m.mount_stiffness, 1e-6);
  EXPECT_NEAR(back.pushrod_stiffness, m.pushrod_stiffness, 1e-6);
  EXPECT_NEAR(back.pushrod_damping, m.pushrod_damping, 1e-9);
  EXPECT_NEAR(back.mount_damping, m.mount_damping, 1e-9);
}

TEST(LinearModel, BleedLinearisationIsTheSlopeOfTheSignedSquareRoot) {
  // (A21): d/dp [Cb sgn(p) sqrt|p|] at dP = Cb / (2 sqrt(dP)); the extracted "Cb/(2 dP)" is wrong.
  const auto h = testing::table2_truth().hydraulics;
  const double dp = h.nominal_pressure, step = 1.0;  // 1 Pa central difference: error ~ step^2/dP^2
  const double slope = h.bleed * (std::sqrt(dp + step) - std::sqrt(dp - step)) / (2.0 * step);
  EXPECT_NEAR(linear::linearised_bleed(h), slope, 1e-9 * slope);
  EXPECT_GT(slope / (h.bleed / (2.0 * dp)), 100.0);  // the unrooted form is off by sqrt(dP) = 2646
  EXPECT_NEAR(linear::series_damping(h), h.piston_area * h.piston_area / (h.leakage + slope),
              1e-9 * linear::series_damping(h));
  // Inverses (A23), (A24), (A33)
  const double kh = linear::hydraulic_stiffness(h);
  EXPECT_NEAR(kh, 2.0 * 1.4e9 * 127e-4 * 127e-4 / 700e-6, 1e-3);
  EXPECT_NEAR(linear::bulk_modulus_from_stiffness(kh, h.piston_area, h.half_volume), h.bulk_modulus, 1e-3);
  EXPECT_NEAR(linear::bleed_from_damping(linear::series_damping(h), h.piston_area, h.leakage, h.nominal_pressure),
              h.bleed, 1e-15);
  EXPECT_NEAR(linear::flow_coefficient_from_gain(linear::velocity_gain(h), h.piston_area, h.supply_pressure,
                                                 h.return_pressure),
              h.flow_coefficient, 1e-18);
}

TEST(LinearModel, ActuatorResponseSignIsMinusAndMatchesStateSpace) {
  // (A27)-(A32): yc = g V/s u - (d + e/s) F yc. The state-space model built from the component
  // equations (A1-A5, A20, A21, A25) must agree with the minus sign and not with the "+" of the
  // extracted (A32)/(41).
  const auto t = testing::table2_truth();
  const auto k = linear::actuator_coefficients(t.hydraulics);
  for (double f : kFrequencies) {
    const double w = 2.0 * M_PI * f;
    const auto v = linear::valve_response(w, t.valve);
    const auto fr = linear::table_force_response(w, t.mechanics);
    const C h = to_std(linear::actuator_response(w, v, fr, k));
    const C plus = to_std(k.g * (v / linear::jw(w))) / (1.0 - (k.d + k.e / C(0.0, w)) * to_std(fr));
    const auto ss = testing::state_space_response(t, w);
    EXPECT_NEAR(std::abs(ss.yc - h), 0.0, 1e-9 * std::abs(h)) << f << " Hz";
    EXPECT_NEAR(std::abs(ss.x - to_std(v)), 0.0, 1e-9 * std::abs(to_std(v))) << f << " Hz";
    if (f > 10.0) {
      EXPECT_GT(std::abs(ss.yc - plus), 0.05 * std::abs(h)) << "the '+' sign should not fit, " << f;
    }
  }
}

TEST(LinearModel, HydraulicLsRowsHoldForExactResponse) {
  // (A38) rebuilt with the corrected sign: the exact H satisfies rows · [g d e] = [hr hi].
  const auto t = testing::table2_truth();
  const auto k = linear::actuator_coefficients(t.hydraulics);
  for (double f : kFrequencies) {
    const double w = 2.0 * M_PI * f;
    const auto v = linear::valve_response(w, t.valve);
    const auto fr = linear::table_force_response(w, t.mechanics);
    const auto h = linear::actuator_response(w, v, fr, k);
    const auto r = linear::hydraulic_ls_rows(w, v, fr, h);
    for (int i = 0; i < 2; ++i) {
      const double lhs = r.m[i][0] * k.g + r.m[i][1] * k.d + r.m[i][2] * k.e;
      const double scale = std::abs(r.m[i][0] * k.g) + std::abs(r.m[i][1] * k.d) + std::abs(r.m[i][2] * k.e);
      EXPECT_NEAR(lhs, r.rhs[i], kRoundOff * scale) << "row " << i << " at " << f << " Hz";
    }
  }
}

TEST(LinearModel, JetDerivativesMatchFiniteDifferences) {
  const auto t = testing::table2_truth();
  const double w = 2.0 * M_PI * 40.0;
  auto valve = [&](const auto* p, auto* out) {
    using T = std::decay_t<decltype(p[0])>;
    const linear::ValveDynamicsParams<T> v{p[0], p[1], p[2]};
    const auto z = linear::valve_response(T(w), v);
    out[0] = z.re;
    out[1] = z.im;
  };
  testing::expect_derivatives_match<3>(valve, {t.valve.natural_frequency, 0.7, 2e-3}, {500.0, 1.0, 1e-3}, 2, "V(jw)");

  auto mech = [&](const auto* p, auto* out) {
    using T = std::decay_t<decltype(p[0])>;
    const linear::MechanicalParams<T> m{T(t.mechanics.table_mass), p[0], p[1], p[2], p[3]};
    const auto z = linear::piston_acceleration_response(T(w), m);
    out[0] = z.re;
    out[1] = z.im;
  };
  const auto& m = t.mechanics;
  testing::expect_derivatives_match<4>(mech, {m.mount_stiffness, m.mount_damping, m.pushrod_stiffness, m.pushrod_damping},
                                       {1e9, 1e5, 1e9, 1e5}, 2, "G(jw)", 1e-4);

  auto act = [&](const auto* p, auto* out) {
    using T = std::decay_t<decltype(p[0])>;
    linear::HydraulicParams<T> h{T(127e-4), T(700e-6), p[1], T(11.9e-12), p[2], T(70e5), p[0], T(275e5), T(5e5)};
    const auto v = linear::valve_response(T(w), linear::ValveDynamicsParams<T>{T(t.valve.natural_frequency),
                                                                                T(t.valve.damping_ratio), T(t.valve.delay)});
    const auto fr = linear::table_force_response(
        T(w), linear::MechanicalParams<T>{T(m.table_mass), T(m.mount_stiffness), T(m.mount_damping),
                                          T(m.pushrod_stiffness), T(m.pushrod_damping)});
    const auto z = linear::actuator_response(T(w), v, fr, linear::actuator_coefficients(h));
    out[0] = z.re;
    out[1] = z.im;
  };
  testing::expect_derivatives_match<3>(act, {1.73e-6, 1.4e9, 2.5e-7}, {1e-6, 1e9, 1e-7}, 2, "H(jw)", 1e-4);
}

TEST(LinearModel, ParameterTablesAreConsistent) {
  for (const auto& row : linear::kValveDynamicsTable) {
    EXPECT_LE(row.lower, row.default_value) << row.name;
    EXPECT_GE(row.upper, row.default_value) << row.name;
  }
  for (const auto& row : linear::kMechanicalTable) EXPECT_GT(row.scale, 0.0) << row.name;
  for (const auto& row : linear::kHydraulicTable) {
    EXPECT_LE(row.lower, row.default_value) << row.name;
    EXPECT_GE(row.upper, row.default_value) << row.name;
  }
}

}  // namespace
}  // namespace hydroid
