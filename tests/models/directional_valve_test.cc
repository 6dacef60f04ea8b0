// Tests of models/valve/opening_table.h and models/valve/directional_valve.h.

#include "models/valve/directional_valve.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/support/derivative_check.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;

const OpeningTable& table_by_name(const std::string& name) {
  const auto& t = report_opening_tables();
  if (name == "PA") return t.PA;
  if (name == "PB") return t.PB;
  if (name == "AT") return t.AT;
  return t.BT;
}

class ReportTable : public ::testing::TestWithParam<const char*> {};

TEST_P(ReportTable, ReproducesPointsAndIsMonotone) {
  const OpeningTable& t = table_by_name(GetParam());
  ASSERT_EQ(t.spool().size(), 8u);
  for (std::size_t k = 0; k < t.spool().size(); ++k) {
    EXPECT_NEAR(t(t.spool()[k]), t.opening()[k], 1e-15) << GetParam() << " point " << k;
  }
  const bool rising = t.opening().back() > t.opening().front();
  double previous = t(-1.0);
  for (int i = 1; i <= 20000; ++i) {
    const double x = -1.0 + 2.0 * i / 20000.0;
    const double y = t(x);
    if (rising) {
      EXPECT_GE(y, previous - 1e-15) << GetParam() << " at x = " << x;
    } else {
      EXPECT_LE(y, previous + 1e-15) << GetParam() << " at x = " << x;
    }
    EXPECT_GE(y, t.min_opening() - 1e-15) << GetParam() << " undershoot at x = " << x;
    EXPECT_LE(y, 1.0 + 1e-15) << GetParam() << " overshoot at x = " << x;
    previous = y;
  }
  EXPECT_DOUBLE_EQ(t.max_opening(), 1.0);  // every table is normalised to 1 (report: QA/max(QA), ...)
}

TEST_P(ReportTable, FlatLeakageSegmentsStayFlatAndSlopeIsContinuousAtKnots) {
  const OpeningTable& t = table_by_name(GetParam());
  // Leakage plateau: between two equal neighbouring values the cubic is exactly constant.
  for (std::size_t k = 0; k + 1 < t.spool().size(); ++k) {
    if (t.opening()[k] == t.opening()[k + 1]) {
      const double mid = 0.5 * (t.spool()[k] + t.spool()[k + 1]);
      EXPECT_EQ(t(mid), t.opening()[k]) << GetParam() << " segment " << k;
    }
  }
  // C^1: the Jet derivative just left and right of every interior knot agree (to O(1e-9 · f'')).
  for (std::size_t k = 1; k + 1 < t.spool().size(); ++k) {
    using J = ceres::Jet<double, 1>;
    const double xk = t.spool()[k];
    const J left = t(J(xk - 1e-9, 0));
    const J right = t(J(xk + 1e-9, 0));
    EXPECT_NEAR(left.v[0], right.v[0], 1e-6) << GetParam() << " knot " << k;
    EXPECT_NEAR(left.v[0], t.tangents()[k], 1e-6) << GetParam() << " knot " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Valve, ReportTable, ::testing::Values("PA", "PB", "AT", "BT"));

TEST(OpeningTable, RejectsInvalidTablesWithMessage) {
  try {
    OpeningTable("X", {0.0, 0.0, 1.0}, {0.0, 0.5, 1.0});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("opening table 'X'"));
    EXPECT_THAT(e.what(), HasSubstr("strictly increasing"));
  }
  try {
    OpeningTable("Y", {0.0, 0.5, 1.0}, {0.0, 0.6, 0.5});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("monotone"));
    EXPECT_THAT(e.what(), HasSubstr("entry 2"));
  }
  EXPECT_THROW(OpeningTable("Z", {0.0, 1.0}, {0.0}), std::invalid_argument);
  EXPECT_THROW(OpeningTable("W", {0.0}, {0.0}), std::invalid_argument);
  EXPECT_THROW(OpeningTable("N", {0.0, 1.0}, {0.0, std::nan("")}), std::invalid_argument);
}

TEST(OpeningTable, HandComputedHermiteValue) {
  // Points (0,0), (1,1), (3,2): d = 1, 0.5; interior tangent 3(1+2)/((4+1)/1 + (2+2)/0.5) = 9/13;
  // end tangents 1 and 0.5. At x = 0.5 (t = 0.5): 0.125·0 + 0.125·1 + 0.5·1 - 0.125·(9/13) = 0.538462.
  const OpeningTable t("hand", {0.0, 1.0, 3.0}, {0.0, 1.0, 2.0});
  EXPECT_NEAR(t.tangents()[1], 9.0 / 13.0, 1e-15);
  EXPECT_NEAR(t(0.5), 0.625 - 0.125 * 9.0 / 13.0, 1e-15);
  // Linear extension with the end tangents.
  EXPECT_NEAR(t(-1.0), -1.0, 1e-15);
  EXPECT_NEAR(t(4.0), 2.5, 1e-15);
}

TEST(DirectionalValve, NominalFlowAtNominalPressureDropAndFullOpening) {
  // x = 1: o_PA = o_BT = 1. dp = dpn: ssqrt(dpn)/sqrt(dpn) = (1 + (dp_t/dpn)^2)^(-1/4) = (1 + 4e-4)^(-1/4)
  // = 0.99990001: Q = Qn to 1e-4 (relative), the stated accuracy of the regularisation.
  const auto p = directional_valve_defaults<double>();
  const double pT = 1e5, pA = 5e6, pS = pA + 5e5, pB = pT + 5e5;
  const auto f = directional_valve_flows(1.0, pS, pT, pA, pB, p);
  const double reg = std::pow(1.0 + 4e-4, -0.25);
  EXPECT_NEAR(f.Q_PA, p.nominal_flow_PA * reg, 1e-12);
  EXPECT_NEAR(f.Q_BT, p.nominal_flow_BT * reg, 1e-12);
  EXPECT_NEAR(f.Q_PA, p.nominal_flow_PA, 1e-4 * p.nominal_flow_PA);
  // x = -1 with the mirrored pressures: PB and AT are fully open.
  const auto g = directional_valve_flows(-1.0, pS, pT, pT + 5e5, pS - 5e5, p);
  EXPECT_NEAR(g.Q_PB, p.nominal_flow_PB * reg, 1e-12);
  EXPECT_NEAR(g.Q_AT, p.nominal_flow_AT * reg, 1e-12);
  EXPECT_GT(g.q_B, 0.0);
  EXPECT_LT(g.q_A, 0.0);
}

TEST(DirectionalValve, SquareRootLawAndNullLeakage) {
  const auto p = directional_valve_defaults<double>();
  // Four times the nominal drop doubles the flow (turbulent law), within the 0.25 (dp_t/dp)^2 error.
  const double q1 = valve_path_flow(p.nominal_flow_PA, 0.5, 5e5);
  const double q4 = valve_path_flow(p.nominal_flow_PA, 0.5, 2e6);
  EXPECT_NEAR(q4 / q1, 2.0, 2.0 * 1e-4);
  EXPECT_NEAR(valve_path_flow(p.nominal_flow_PA, 0.5, -5e5), -q1, 1e-18);
  // Closed spool (x = 0): only the leakage openings. p_S = 20 MPa, p_A = p_B = 10 MPa, p_T = 0:
  // Q_PA = Qn L_PA sqrt(10e6/0.5e6) (1 + 1e-12)^(-1/4) = 6.667e-4 · 5.86e-4 · 4.4721 = 1.7471e-6 m^3/s.
  const auto f = directional_valve_flows(0.0, 20e6, 0.0, 10e6, 10e6, p);
  const double s = std::sqrt(10e6 / 5e5);
  EXPECT_NEAR(f.Q_PA, p.nominal_flow_PA * 5.86e-4 * s, 1e-12);
  EXPECT_NEAR(f.Q_AT, p.nominal_flow_AT * 1.15e-3 * s, 1e-12);
  EXPECT_NEAR(f.q_A, (5.86e-4 - 1.15e-3) * p.nominal_flow_PA * s, 1e-12);
  // Effect off: the closed spool is tight.
  const auto tight = directional_valve_flows(0.0, 20e6, 0.0, 10e6, 10e6, p, report_opening_tables(),
                                             DirectionalValveEffects{false});
  EXPECT_EQ(tight.q_A, 0.0);
  EXPECT_EQ(tight.q_B, 0.0);
  EXPECT_EQ(tight.q_P, 0.0);
  // Continuity: supply minus tank flow = net flow out of A and B, at any state.
  for (double x : {-0.9, -0.3, 0.0, 0.25, 0.7}) {
    const auto g = directional_valve_flows(x, 18e6, 2e5, 7e6, 12e6, p);
    EXPECT_NEAR(g.q_P - g.q_T, g.q_A + g.q_B, 1e-15) << x;
  }
}

TEST(DirectionalValve, OpeningsReproduceReportTablesWithDefaultLeakage) {
  const auto p = directional_valve_defaults<double>();
  const auto& t = report_opening_tables();
  for (double x : {-1.0, -0.7, -0.45, 0.0, 0.3, 0.5, 0.8, 1.0}) {
    const auto o = valve_openings(x, p, t);
    EXPECT_NEAR(o.PA, t.PA(x), 1e-12) << x;
    EXPECT_NEAR(o.PB, t.PB(x), 1e-12) << x;
    EXPECT_NEAR(o.AT, t.AT(x), 1e-12) << x;
    EXPECT_NEAR(o.BT, t.BT(x), 1e-12) << x;
  }
}

TEST(DirectionalValve, CommandSaturation) {
  EXPECT_NEAR(valve_command_saturation(5.0), 1.0, 1e-5);   // eps^2/(4d) = 1e-4/16
  EXPECT_NEAR(valve_command_saturation(-5.0), -1.0, 1e-5);
  EXPECT_NEAR(valve_command_saturation(0.3), 0.3, 1e-4);
  EXPECT_EQ(valve_command_saturation(0.0), 0.0);
}

// Grid over spool position (knots, plateaus, centre), port pressures (dp = 0 on every path included)
// and parameters: finite values, Jet derivatives = central differences.
TEST(DirectionalValve, DerivativesMatchFiniteDifferencesOnGrid) {
  auto f = [](const auto* in, auto* out) {
    using T = std::decay_t<decltype(in[0])>;
    DirectionalValveParams<T> q{in[5], in[6], in[7], in[8], in[9], in[9], in[10], in[10]};
    const auto flows = directional_valve_flows(in[0], in[1], in[2], in[3], in[4], q);
    out[0] = flows.q_A;
    out[1] = flows.q_B;
    out[2] = flows.q_P;
  };
  const double qn = 6.667e-4;
  for (double x : {-1.0, -0.7, -0.35, -1e-3, 0.0, 0.1, 0.2, 0.5, 0.95}) {
    for (auto pr : {std::array<double, 4>{20e6, 0.0, 10e6, 8e6}, std::array<double, 4>{10e6, 1e5, 10e6, 1e5},
                    std::array<double, 4>{5e5, 5e5, 5e5, 5e5}, std::array<double, 4>{15e6, 2e5, 15e6 + 3e3, 2e5 - 3e3}}) {
      const std::array<double, 11> in{x, pr[0], pr[1], pr[2], pr[3], qn, 1.2 * qn, 0.8 * qn, qn, 5.86e-4, 1.15e-3};
      const std::array<double, 11> scale{1e-2, 1e4, 1e4, 1e4, 1e4, qn, qn, qn, qn, 1e-3, 1e-3};
      hydroid::testing::expect_derivatives_match<11>(f, in, scale, 3, "x=" + std::to_string(x) + " pS=" +
                                                                          std::to_string(pr[0]) + " pA=" +
                                                                          std::to_string(pr[2]));
    }
  }
}

}  // namespace
}  // namespace hydroid
