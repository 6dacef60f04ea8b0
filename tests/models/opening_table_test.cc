// Tests of the linear interpolation of models/valve/opening_table.h (the Simulink lookup-table
// choice; the monotone cubic is tested in directional_valve_test.cc): straight lines between the
// points, exact away from the knot blends (at every interval midpoint), the stated value error
// inside the blends ((d_k - d_{k-1}) w_k / 4 at a corner of two slopes; 8 |d| w_k / 27 on the sloped
// side next to a flat, which stays exactly flat), monotone, and a continuous Jet derivative.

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

/// The blend at interior knot k: its reach below and above x_k and the largest deviation from the
/// straight lines inside it (opening_table.h): (d_k - d_{k-1}) w / 4 for a corner of two sloped
/// lines, 8 |d| w / 27 on the sloped side of a corner with a flat, w = 0.01 min(h_{k-1}, h_k).
struct Blend {
  double before = 0.0, after = 0.0, w = 0.0;
  bool next_to_flat = false;
  double sloped = 0.0;  ///< next to a flat: the sloped line's slope
  double bound = 0.0;
};

Blend blend_at(const OpeningTable& t, std::size_t k) {
  Blend b;
  b.w = kLinearBlendFraction * std::min(t.spool()[k] - t.spool()[k - 1], t.spool()[k + 1] - t.spool()[k]);
  const double d0 = slope(t, k - 1), d1 = slope(t, k);
  b.next_to_flat = (d0 == 0.0) != (d1 == 0.0);
  if (b.next_to_flat) {
    b.sloped = d0 == 0.0 ? d1 : d0;
    (d0 == 0.0 ? b.after : b.before) = 2.0 * b.w;
    b.bound = 8.0 * std::abs(b.sloped) * b.w / 27.0;
  } else {
    b.before = b.after = b.w;
    b.bound = std::abs(d1 - d0) * b.w / 4.0;
  }
  return b;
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
  // Interior knots: a corner of two sloped lines is off by (d_k - d_{k-1}) w_k / 4 at the knot; next
  // to a flat the knot keeps its value exactly. Never more than 2.7e-4 for the report's tables.
  double largest = 0.0;
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const Blend b = blend_at(t, k);
    EXPECT_DOUBLE_EQ(t.blend_before()[k], b.before) << GetParam() << " knot " << k;
    EXPECT_DOUBLE_EQ(t.blend_after()[k], b.after) << GetParam() << " knot " << k;
    const double error = b.next_to_flat ? 0.0 : (slope(t, k) - slope(t, k - 1)) * b.w / 4.0;
    EXPECT_NEAR(t(t.spool()[k]), t.opening()[k] + error, 1e-15) << GetParam() << " knot " << k;
    largest = std::max(largest, b.bound);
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
      const Blend b = blend_at(t, k);
      if (x > t.spool()[k] - b.before && x < t.spool()[k] + b.after) bound = b.bound;
    }
    EXPECT_LE(std::abs(t(x) - exact), bound + 1e-15) << GetParam() << " at x = " << x;
  }
}

TEST_P(LinearReportTable, FlatSegmentsStayExactlyFlat) {
  // The leakage floors: every x of a segment with equal end values reads that value exactly, up to
  // and including its corners.
  const OpeningTable& t = linear_table(GetParam());
  int flat_segments = 0;
  for (std::size_t k = 0; k + 1 < t.spool().size(); ++k) {
    if (t.opening()[k] != t.opening()[k + 1]) continue;
    ++flat_segments;
    for (int i = 0; i <= 1000; ++i) {
      const double x = t.spool()[k] + (t.spool()[k + 1] - t.spool()[k]) * i / 1000.0;
      EXPECT_EQ(t(x), t.opening()[k]) << GetParam() << " at x = " << x;
    }
  }
  EXPECT_EQ(flat_segments, 2) << GetParam();  // the report's tables: two leakage segments each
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
    const double xk = t.spool()[k];
    const Blend b = blend_at(t, k);
    const double before = slope(t, k - 1), after = slope(t, k);
    // Outside the blend the slopes of the two lines; at the knot their mean (two sloped lines) or
    // the flat's 0; at either blend edge the derivative is the same from both sides.
    EXPECT_NEAR(derivative(xk - b.before - 0.5 * b.w), before, 1e-12) << GetParam() << " knot " << k;
    EXPECT_NEAR(derivative(xk + b.after + 0.5 * b.w), after, 1e-12) << GetParam() << " knot " << k;
    EXPECT_NEAR(derivative(xk), b.next_to_flat ? 0.0 : 0.5 * (before + after), 1e-12) << GetParam() << " knot " << k;
    for (double edge : {xk - b.before, xk + b.after}) {
      EXPECT_NEAR(derivative(edge - 1e-12), derivative(edge + 1e-12), 1e-8 * (1.0 + std::abs(after - before)))
          << GetParam() << " knot " << k << " blend edge " << edge;
    }
    // Through the blend the slope moves without jumps: at most (d_k - d_{k-1}) / (2 w) per unit x
    // (the quadratic), 4 |d| / (2 w) next to a flat (the cubic's slope d t (4 - 3 t)).
    const double reach = b.before + b.after;
    const double rate = b.next_to_flat ? 4.0 * std::abs(b.sloped) / reach : std::abs(after - before) / (2.0 * b.w);
    double last = derivative(xk - b.before);
    for (int i = 1; i <= 2000; ++i) {
      const double x = xk - b.before + reach * i / 2000.0;
      const double d = derivative(x);
      EXPECT_LE(std::abs(d - last), rate * reach / 2000.0 + 1e-9) << GetParam() << " at x = " << x;
      last = d;
    }
    // The Jet agrees with a central difference inside the blend.
    const double inside = b.next_to_flat ? (b.after > 0.0 ? xk + 0.6 * b.w : xk - 0.6 * b.w) : xk + 0.3 * b.w;
    auto f = [&](const auto* in, auto* out) { out[0] = t(in[0]); };
    testing::expect_derivatives_match<1>(f, {inside}, {b.w}, 1, std::string(GetParam()) + " blend", 1e-6);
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

TEST(LinearOpeningTable, FlatLeakagePlateauExactUpToItsCornerCubicOnTheSlopedSide) {
  const OpeningTable& t = linear_table("PA");  // 5.86e-4 on [-1, 0], rising after 0 with d = 0.1616
  EXPECT_EQ(t(-0.5), 5.86e-4);
  EXPECT_EQ(t(-0.001), 5.86e-4);
  EXPECT_EQ(t(0.0), 5.86e-4);
  // x = 1e-3 is t = 1/4 of the 4e-3 reach (w = 0.01 x 0.2): 5.86e-4 + 0.1616 4e-3 (2/16 - 1/64),
  // 9.09e-5 below the line (bound 8 d w / 27 = 9.58e-5).
  const double d = (0.0329 - 5.86e-4) / 0.2;
  EXPECT_NEAR(t(1e-3), 5.86e-4 + d * 4e-3 * (2.0 / 16.0 - 1.0 / 64.0), 1e-15);
  EXPECT_NEAR(5.86e-4 + d * 1e-3 - t(1e-3), 9.09e-5, 5e-8);
  EXPECT_NEAR(t(5e-3), 5.86e-4 + d * 5e-3, 1e-15);  // past the reach: the line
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
  const auto p = directional_valve_defaults<double>();
  const auto& tables = report_opening_tables(OpeningInterpolation::linear);
  const ValveOpenings<double> o = valve_openings(0.3, p, tables);
  const double shape = (0.5 * (0.0329 + 0.1003) - 5.86e-4) / (1.0 - 5.86e-4);
  EXPECT_NEAR(o.PA, p.null_leakage_PA + (1.0 - p.null_leakage_PA) * shape, 1e-15);
  const ValveOpenings<double> cubic = valve_openings(0.3, p, report_opening_tables());
  EXPECT_GT(std::abs(cubic.PA - o.PA), 1e-3);  // the two interpolations differ between the points
}

}  // namespace
}  // namespace hydroid
