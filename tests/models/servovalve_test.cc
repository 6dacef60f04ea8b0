// Tests of models/valve/servovalve.h (paper eqs. (7)-(15)).
#include "models/valve/servovalve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/support/derivative_check.h"

namespace hydroid {
namespace {

constexpr double kBar = 1e5;

ServovalveEffects effects(bool overlap, bool null_leakage, bool losses) { return {overlap, null_leakage, losses}; }

TEST(Servovalve, DefaultsMatchPaperTable2) {
  const auto p = servovalve_defaults<double>();
  // Table 2: Kb "equivalent to 600 l/min @ 70 bar", Kf "400 l/min @ 70 bar".
  EXPECT_NEAR(p.valve_body_coefficient * std::sqrt(70 * kBar) * 60000.0, 600.0, 0.5);
  EXPECT_NEAR(p.manifold_coefficient * std::sqrt(70 * kBar) * 60000.0, 400.0, 0.5);
  EXPECT_DOUBLE_EQ(p.return_pressure, 5 * kBar);
}

TEST(Servovalve, OverlapIsExactlyQuadraticInsideAndContinuousAtL) {
  const double L = 0.02;
  for (double x : {-0.02, -0.013, -1e-3, 0.0, 1e-5, 0.007, 0.0199}) {
    EXPECT_DOUBLE_EQ(overlap_opening(x, L), x * std::abs(x) / (2 * L)) << x;
  }
  for (double x : {0.0201, 0.3, 1.0}) {
    EXPECT_DOUBLE_EQ(overlap_opening(x, L), x - L / 2);
    EXPECT_DOUBLE_EQ(overlap_opening(-x, L), -x + L / 2);
  }
  // Value L/2 and slope 1 from both sides of |x| = L (one-sided differences, step 1e-7: the one-sided
  // truncation error is h/(2L) = 2.5e-6 inside, 0 outside).
  const double h = 1e-7;
  EXPECT_DOUBLE_EQ(overlap_opening(L, L), L / 2);
  EXPECT_NEAR((overlap_opening(L, L) - overlap_opening(L - h, L)) / h, 1.0, 5e-6);
  EXPECT_NEAR((overlap_opening(L + h, L) - overlap_opening(L, L)) / h, 1.0, 1e-8);
  EXPECT_NEAR((overlap_opening(-L, L) - overlap_opening(-L - h, L)) / h, 1.0, 1e-8);
  // Slope 0 at null: the overlap region gives no flow gain at x = 0.
  EXPECT_NEAR(overlap_opening(h, L) / h, 0.0, 1e-5);
}

// L = 0 is no overlap (xv = x, finite at x = 0), and L -> 0+ approaches it continuously: |xv - x|
// <= L/2 everywhere, so a diagnosis refit of the overlap effect can reach the model without it.
TEST(Servovalve, ZeroOverlapIsTheIdentityAndTheLimitOfSmallOverlaps) {
  for (double x : {-1.0, -0.01, 0.0, 1e-9, 0.3}) EXPECT_EQ(overlap_opening(x, 0.0), x) << x;
  for (double small : {1e-3, 1e-6, 1e-9})
    for (double x : {-0.5, -1e-4, 0.0, 2e-10, 1e-4, 0.5}) {
      const double xv = overlap_opening(x, small);
      ASSERT_TRUE(std::isfinite(xv));
      EXPECT_LE(std::abs(xv - x), 0.5 * small * (1.0 + 1e-12) + 1e-16 * std::abs(x)) << x << " " << small;  // + rounding of x - L/2
    }
}

// Known orifice flow, no losses: q1 = Kv xv sqrt(pa - p1). The regularised phi deviates by
// < 0.25 (dp_t/dp)^2 = 8e-6 relative at dp = 175 bar; the smooth xv^+ by eps^2/(4 xv^2) ~ 1e-8.
TEST(Servovalve, OrificeFlowAtKnownPressureDrop) {
  const auto p = servovalve_defaults<double>();
  const double x = 0.5, xv = 0.5 - 0.01, pa = 275 * kBar, p1 = 100 * kBar, p2 = 80 * kBar;
  const auto f = servovalve_flows(x, pa, p1, p2, p, effects(true, false, false));
  EXPECT_DOUBLE_EQ(f.xv, xv);
  const double q1 = 4e-6 * xv * std::sqrt(175 * kBar);  // 8.2e-3 m^3/s = 492 l/min
  const double q2 = 4e-6 * xv * std::sqrt(75 * kBar);
  EXPECT_NEAR(f.q1, q1, 1e-5 * q1);
  EXPECT_NEAR(f.q2, q2, 5e-5 * q2);
  EXPECT_NEAR(f.q_supply, f.q1, 1e-7 * q1);  // only the P->1 land draws from pa
  EXPECT_NEAR(f.q_return, f.q2, 1e-7 * q2);
  EXPECT_EQ(f.pv1, p1);
  // Mirror: x < 0 connects 1 -> T and P -> 2; q1 < 0 (out of side 1), q2 < 0 (into side 2).
  const auto g = servovalve_flows(-x, pa, p1, p2, p, effects(true, false, false));
  EXPECT_NEAR(g.q1, -4e-6 * xv * std::sqrt(95 * kBar), 5e-5 * q1);
  EXPECT_NEAR(g.q2, -4e-6 * xv * std::sqrt(195 * kBar), 5e-5 * q1);
  EXPECT_NEAR(g.q_supply, -g.q2, 1e-7 * q1);
}

TEST(Servovalve, SeriesCoefficientIsTheTurbulentSeriesLaw) {
  // 1/Ks^2 = 1/K1^2 + 1/K2^2: 3-4-(12/5) triangle.
  EXPECT_DOUBLE_EQ(series_coefficient(3.0, 4.0), 2.4);
  EXPECT_DOUBLE_EQ(series_coefficient(0.0, 4.0), 0.0);
  const auto p = servovalve_defaults<double>();
  const double Kl = loss_coefficient(p);
  EXPECT_NEAR(1 / (Kl * Kl), 1 / (3.78e-6 * 3.78e-6) + 1 / (2.52e-6 * 2.52e-6), 1e-12 / (Kl * Kl));
}

// The closed-form series solution satisfies the orifice law (10)-(13) and the loss law (14)-(15)
// simultaneously. (14)-(15) hold by construction to round-off; the orifice law to the phi
// regularisation: the path flow is low by delta = 0.25 (dp_t/dp_path)^2 relative, which raises the
// land drop by 2 delta dp_loss, so the land law holds to delta (1 + dp_loss/dp_land) relative
// (+ eps_x^2/(4 xv^2) ~ 1e-8 from the smooth xv^+).
TEST(Servovalve, PressureLossesConsistentWithOrificeLaw) {
  const auto p = servovalve_defaults<double>();
  const double Kl = loss_coefficient(p);
  const double pa = 270 * kBar;
  struct Case { double x, p1, p2; };
  for (const Case c : {Case{0.8, 150 * kBar, 60 * kBar}, Case{0.3, 200 * kBar, 100 * kBar},
                       Case{-0.6, 120 * kBar, 140 * kBar}, Case{-1.0, 180 * kBar, 50 * kBar}}) {
    const auto f = servovalve_flows(c.x, pa, c.p1, c.p2, p);
    const std::string at = "x = " + std::to_string(c.x);
    // (14), (15)
    EXPECT_NEAR(f.pv1 - c.p1, f.q1 * std::abs(f.q1) / (Kl * Kl), 1e-9 * kBar) << at;
    EXPECT_NEAR(c.p2 - f.pv2, f.q2 * std::abs(f.q2) / (Kl * Kl), 1e-9 * kBar) << at;
    // (10)-(13), exact sgn-sqrt law
    const double xv = f.xv, Kv = p.flow_coefficient;
    auto phi = [](double d) { return std::copysign(std::sqrt(std::abs(d)), d); };
    const double q1 = xv >= 0 ? Kv * xv * phi(pa - f.pv1) : Kv * xv * phi(f.pv1 - p.return_pressure);
    const double q2 = xv >= 0 ? Kv * xv * phi(f.pv2 - p.return_pressure) : Kv * xv * phi(pa - f.pv2);
    auto tolerance = [&](double dp_path, double dp_loss, double dp_land) {
      const double delta = 0.25 * std::pow(1 * kBar / dp_path, 2);
      return 1.1 * delta * (1 + std::abs(dp_loss / dp_land)) + 1e-8;
    };
    const double loss1 = f.pv1 - c.p1, loss2 = c.p2 - f.pv2;
    const double tol1 = xv >= 0 ? tolerance(pa - c.p1, loss1, pa - f.pv1) : tolerance(c.p1 - p.return_pressure, loss1, f.pv1 - p.return_pressure);
    const double tol2 = xv >= 0 ? tolerance(c.p2 - p.return_pressure, loss2, f.pv2 - p.return_pressure) : tolerance(pa - c.p2, loss2, pa - f.pv2);
    EXPECT_NEAR(f.q1, q1, tol1 * std::abs(q1)) << at;
    EXPECT_NEAR(f.q2, q2, tol2 * std::abs(q2)) << at;
    EXPECT_LT(tol1 + tol2, 1e-3) << at;  // the check is meaningful
    // The losses matter: pv1 differs from p1 by bars, not round-off.
    EXPECT_GT(std::abs(f.pv1 - c.p1), 1 * kBar) << at;
  }
  // Hand value: x = 1 (xv = 0.99), pa - p1 = 100 bar: Ks = 1/sqrt(1/(3.96e-6)^2 + 1/Kl^2).
  const auto f = servovalve_flows(1.0, 200 * kBar, 100 * kBar, 50 * kBar, p);
  const double Ks = 1 / std::sqrt(1 / std::pow(3.96e-6, 2) + 1 / std::pow(3.78e-6, 2) + 1 / std::pow(2.52e-6, 2));
  // phi regularisation at 100 bar: 0.25 (1/100)^2 = 2.5e-5 relative.
  EXPECT_NEAR(f.q1, Ks * std::sqrt(100 * kBar), 3e-5 * f.q1);  // 1.85e-6 * 3162 = 5.86e-3 m^3/s
}

// Null leakage: with the spool centred inside the overlap, every land conducts through x_n. At the
// symmetric pressures p1 = p2 = (pa + Pr)/2 the port flows vanish and the supply flow is
// 2 Ks(Kv x_n, Kl) sqrt((pa - Pr)/2).
TEST(Servovalve, NullLeakageFlow) {
  const auto p = servovalve_defaults<double>();
  const double pa = 275 * kBar, pm = (pa + p.return_pressure) / 2;
  const auto f = servovalve_flows(0.0, pa, pm, pm, p, effects(true, true, true));
  const double Ks = series_coefficient(p.flow_coefficient * (p.null_opening + 0.5e-4), loss_coefficient(p));
  EXPECT_NEAR(f.q1, 0.0, 1e-15);
  EXPECT_NEAR(f.q2, 0.0, 1e-15);
  EXPECT_NEAR(f.q_supply, 2 * Ks * std::sqrt(pa - pm), 1e-4 * f.q_supply);  // ~ 1.1 l/min
  EXPECT_NEAR(f.q_supply, f.q_return, 1e-18);
  const auto g = servovalve_flows(0.0, pa, pm, pm, p, effects(true, false, true));
  EXPECT_LT(g.q_supply, 0.06 * f.q_supply);  // without the effect only the eps_x/2 regularisation flows
}

// Jet vs finite differences and finiteness over a grid of states and parameters including x = 0,
// |x| = L, dp = 0 across every land, and all effect combinations.
TEST(Servovalve, DerivativesMatchFiniteDifferencesOnGrid) {
  const auto p0 = servovalve_defaults<double>();
  const double pa = 250 * kBar;
  int cases = 0;
  for (int mask = 0; mask < 8; ++mask) {
    const ServovalveEffects e = effects(mask & 1, mask & 2, mask & 4);
    for (double x : {-1.0, -0.3, -0.02, -0.01, 0.0, 1e-4, 0.02, 0.05, 0.7}) {
      for (double p1 : {p0.return_pressure, 60 * kBar, pa}) {
        for (double p2 : {p0.return_pressure, 130 * kBar, pa}) {
          auto f = [&](const auto* in, auto* out) {
            using T = std::remove_const_t<std::remove_pointer_t<decltype(in)>>;
            ServovalveParams<T> p{in[4], in[5], in[6], in[7], in[8], T(p0.return_pressure)};
            const auto r = servovalve_flows(in[0], in[1], in[2], in[3], p, e);
            out[0] = r.q1;
            out[1] = r.q2;
            out[2] = r.q_supply;
            out[3] = r.pv1;
            out[4] = r.pv2;
          };
          // dp = 0 sits in the laminar core of phi (width dp_t = 1 bar >> FD step 10 Pa); |x| = L is a
          // C^1 switch. The x step is 1e-9 (scale 1e-3): at x = 0 the overlap's curvature 1/L makes the
          // central difference of the (zero) slope h/(2L), which must stay below the tiny null flow's
          // derivative scale. Tolerance 2e-4.
          testing::expect_derivatives_match<9>(
              f, {x, pa, p1, p2, p0.flow_coefficient, p0.overlap, p0.null_opening, p0.valve_body_coefficient,
                  p0.manifold_coefficient},
              {1e-3, 1e7, 1e7, 1e7, 4e-6, 0.02, 1e-3, 4e-6, 2.5e-6}, 5,
              "mask " + std::to_string(mask) + " x " + std::to_string(x) + " p1 " + std::to_string(p1) + " p2 " +
                  std::to_string(p2),
              2e-4);
          ++cases;
        }
      }
    }
  }
  EXPECT_EQ(cases, 8 * 9 * 9);
}

}  // namespace
}  // namespace hydroid
