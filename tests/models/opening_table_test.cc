// Tests of the linear interpolation of models/valve/opening_table.h (the Simulink lookup-table
// choice; the monotone cubic is tested in directional_valve_test.cc): straight lines between the
// points, exact away from the knot blends (at every interval midpoint), the stated value error
// (d_k - d_{k-1}) w_k / 4 inside the blends, monotone, and a continuous Jet derivative.

#include <ceres/jet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "models/valve/directional_valve.h"
#include "tests/support/derivative_check.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;

const OpeningTable& linear_table(const std::string& name) {
  const auto& t = report_opening_tables(OpeningInterpolation::linear);
  if (name == "PA") return t.PA;
  if (name == "PB") return t.PB;
  if (name == "AT") return t.AT;
  return t.BT;
}

/// The exact piecewise-linear interpolation of the table's points (written apart from the table).
double straight_lines(const OpeningTable& t, double x) {
  const auto& xs = t.spool();
  const auto& ys = t.opening();
  std::size_t k = 0;
  while (k + 2 < xs.size() && x > xs[k + 1]) ++k;
  return ys[k] + (ys[k + 1] - ys[k]) / (xs[k + 1] - xs[k]) * (x - xs[k]);
}

double slope(const OpeningTable& t, std::size_t k) {
  return (t.opening()[k + 1] - t.opening()[k]) / (t.spool()[k + 1] - t.spool()[k]);
}

class LinearReportTable : public ::testing::TestWithParam<const char*> {};

TEST_P(LinearReportTable, StraightLinesExactAtMidpointsAndStatedErrorAtKnots) {
  const OpeningTable& t = linear_table(GetParam());
  ASSERT_EQ(t.interpolation(), OpeningInterpolation::linear);
  const std::size_t n = t.spool().size();
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double mid = 0.5 * (t.spool()[k] + t.spool()[k + 1]);
    EXPECT_NEAR(t(mid), 0.5 * (t.opening()[k] + t.opening()[k + 1]), 1e-15) << GetParam() << " interval " << k;
  }
  // End points: no blend, the table's values exactly.
  EXPECT_EQ(t(t.spool().front()), t.opening().front());
  EXPECT_NEAR(t(t.spool().back()), t.opening().back(), 1e-15);
  // Interior knots: the blend's largest deviation, (d_k - d_{k-1}) w_k / 4 with
  // w_k = 0.01 min(h_{k-1}, h_k), and never more than 2.7e-4 for the report's tables.
  double largest = 0.0;
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double w = kLinearBlendFraction * std::min(t.spool()[k] - t.spool()[k - 1], t.spool()[k + 1] - t.spool()[k]);
    EXPECT_DOUBLE_EQ(t.blend_half_widths()[k], w);
    const double error = (slope(t, k) - slope(t, k - 1)) * w / 4.0;
    EXPECT_NEAR(t(t.spool()[k]), t.opening()[k] + error, 1e-15) << GetParam() << " knot " << k;
    largest = std::max(largest, std::abs(error));
  }
  EXPECT_LT(largest, 2.71e-4) << GetParam();
}

TEST_P(LinearReportTable, DeviatesFromTheLinesOnlyInsideTheBlendsAndBoundedThere) {
  const OpeningTable& t = linear_table(GetParam());
  const std::size_t n = t.spool().size();
  for (int i = 0; i <= 40000; ++i) {
    const double x = -1.05 + 2.1 * i / 40000.0;
    const double exact = straight_lines(t, x);
    double bound = 0.0;  // the blend's deviation bound at x (0 outside every blend)
    for (std::size_t k = 1; k + 1 < n; ++k) {
      const double w = t.blend_half_widths()[k];
      if (std::abs(x - t.spool()[k]) < w) bound = std::abs(slope(t, k) - slope(t, k - 1)) * w / 4.0;
    }
    EXPECT_LE(std::abs(t(x) - exact), bound + 1e-15) << GetParam() << " at x = " << x;
  }
}

TEST_P(LinearReportTable, MonotoneWithoutOvershoot) {
  const OpeningTable& t = linear_table(GetParam());
  const bool rising = t.opening().back() > t.opening().front();
  double previous = t(-1.0);
  for (int i = 1; i <= 40000; ++i) {
    const double x = -1.0 + 2.0 * i / 40000.0;
    const double y = t(x);
    if (rising) {
      EXPECT_GE(y, previous) << GetParam() << " at x = " << x;
    } else {
      EXPECT_LE(y, previous) << GetParam() << " at x = " << x;
    }
    EXPECT_GE(y, t.min_opening()) << GetParam() << " undershoot at x = " << x;
    EXPECT_LE(y, 1.0 + 1e-15) << GetParam() << " overshoot at x = " << x;
    previous = y;
  }
}

TEST_P(LinearReportTable, JetDerivativeIsContinuousAcrossKnotsAndBlendEdges) {
  using J = ceres::Jet<double, 1>;
  const OpeningTable& t = linear_table(GetParam());
  const std::size_t n = t.spool().size();
  auto derivative = [&](double x) { return t(J(x, 0)).v[0]; };
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double xk = t.spool()[k], w = t.blend_half_widths()[k];
    const double before = slope(t, k - 1), after = slope(t, k);
    // Outside the blend the slopes of the two lines; at the knot their mean; at either blend edge
    // the derivative is the same from both sides (the quadratic's slope meets the line's).
    EXPECT_NEAR(derivative(xk - 1.5 * w), before, 1e-12) << GetParam() << " knot " << k;
    EXPECT_NEAR(derivative(xk + 1.5 * w), after, 1e-12) << GetParam() << " knot " << k;
    EXPECT_NEAR(derivative(xk), 0.5 * (before + after), 1e-12) << GetParam() << " knot " << k;
    for (double edge : {xk - w, xk + w}) {
      EXPECT_NEAR(derivative(edge - 1e-12), derivative(edge + 1e-12), 1e-8 * (1.0 + std::abs(after - before)))
          << GetParam() << " knot " << k << " blend edge " << edge;
    }
    // Through the blend the slope moves linearly: no jump between neighbouring points 1e-3 w apart
    // larger than (d_k - d_{k-1}) 1e-3 / 2 (plus rounding).
    double last = derivative(xk - w);
    for (int i = 1; i <= 2000; ++i) {
      const double x = xk - w + 2.0 * w * i / 2000.0;
      const double d = derivative(x);
      EXPECT_LE(std::abs(d - last), std::abs(after - before) * 1e-3 * 0.5 + 1e-9) << GetParam() << " at x = " << x;
      last = d;
    }
    // The Jet agrees with a central difference inside the blend.
    auto f = [&](const auto* in, auto* out) { out[0] = t(in[0]); };
    testing::expect_derivatives_match<1>(f, {xk + 0.3 * w}, {w}, 1, std::string(GetParam()) + " blend", 1e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(Valve, LinearReportTable, ::testing::Values("PA", "PB", "AT", "BT"));

TEST(LinearOpeningTable, HandComputedValues) {
  // Points (0,0), (1,1), (3,2): slopes 1 and 0.5; w_1 = 0.01 min(1, 2) = 0.01. Midpoints on the
  // lines; at the knot 1 + (0.5 - 1) 0.01 / 4 = 0.99875; 0.6 w left of it
  // 1 - 0.006 + (-0.5) (0.004)^2 / 0.04 = 0.9938.
  const OpeningTable t("hand", {0.0, 1.0, 3.0}, {0.0, 1.0, 2.0}, OpeningInterpolation::linear);
  EXPECT_NEAR(t(0.5), 0.5, 1e-15);
  EXPECT_NEAR(t(2.0), 1.5, 1e-15);
  EXPECT_NEAR(t(1.0), 0.99875, 1e-15);
  EXPECT_NEAR(t(0.994), 0.9938, 1e-15);
  EXPECT_NEAR(t(1.02), 1.01, 1e-15);
  // Linear extension with the end slopes, as Simulink's default extrapolation.
  EXPECT_NEAR(t(-1.0), -1.0, 1e-15);
  EXPECT_NEAR(t(4.0), 2.5, 1e-15);
}

TEST(LinearOpeningTable, FlatLeakagePlateauExactAwayFromItsCorner) {
  const OpeningTable& t = linear_table("PA");  // 5.86e-4 on [-1, 0], rising after 0
  EXPECT_EQ(t(-0.5), 5.86e-4);
  EXPECT_EQ(t(-0.003), 5.86e-4);  // w = 2e-3 at x = 0
  EXPECT_GT(t(-0.001), 5.86e-4);  // inside the blend: raised by at most 8.1e-5
  EXPECT_LT(t(-0.001), 5.86e-4 + 8.1e-5);
}

TEST(LinearOpeningTable, InterpolationNamesRoundTrip) {
  for (OpeningInterpolation i : {OpeningInterpolation::monotone_cubic, OpeningInterpolation::linear})
    EXPECT_EQ(opening_interpolation_from_name(opening_interpolation_name(i)), i);
  try {
    opening_interpolation_from_name("spline");
    FAIL() << "expected std::out_of_range";
  } catch (const std::out_of_range& e) {
    EXPECT_THAT(e.what(), HasSubstr("monotone_cubic or linear"));
  }
}

TEST(LinearOpeningTable, ValveOpeningsFollowTheTables) {
  // The valve's openings o = L + (1 - L) shape read the linear tables: at x = 0.3 (midpoint of
  // PA's 0.2..0.4) the shape is the straight line's.
  const auto p = default_directional_valve_params<double>();
  const auto& tables = report_opening_tables(OpeningInterpolation::linear);
  const ValveOpenings<double> o = valve_openings(0.3, p, tables);
  const double shape = (0.5 * (0.0329 + 0.1003) - 5.86e-4) / (1.0 - 5.86e-4);
  EXPECT_NEAR(o.PA, p.null_leakage_PA + (1.0 - p.null_leakage_PA) * shape, 1e-15);
  const ValveOpenings<double> cubic = valve_openings(0.3, p, report_opening_tables());
  EXPECT_GT(std::abs(cubic.PA - o.PA), 1e-3);  // the two interpolations differ between the points
}

}  // namespace
}  // namespace hydroid
