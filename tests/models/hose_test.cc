// Tests of models/hose/hose.h: pressure build-up rate B/V, orifice law, inverse drop, derivatives.

#include "models/hose/hose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/support/derivative_check.h"

namespace hydroid {
namespace {

TEST(Hose, PressureBuildUpRateIsBulkModulusOverVolume) {
  const auto p = hose_defaults<double>();
  // 1 L/min net inflow: dp/dt = 7e8 / 8.5e-4 · 1.6667e-5 = 1.37255e7 Pa/s (hand value).
  const double q = 1.0e-3 / 60.0;
  EXPECT_NEAR(hose_pressure_rate(q, 0.0, p), 7e8 / 8.5e-4 * q, 1e-6);
  EXPECT_NEAR(hose_pressure_rate(q, 0.0, p), 1.372549e7, 1.0);
  EXPECT_EQ(hose_pressure_rate(q, q, p), 0.0);
  EXPECT_NEAR(hose_pressure_rate(0.0, q, p), -hose_pressure_rate(q, 0.0, p), 1e-9);
  // Integrating a constant net inflow for 1 ms (the law is linear: exact) raises p by rate · 1e-3.
  double ph = 1e6;
  for (int i = 0; i < 1000; ++i) ph += 1e-6 * hose_pressure_rate(q, 0.0, p);
  EXPECT_NEAR(ph - 1e6, 1.372549e4, 1e-2);
}

TEST(Hose, OrificeLossAtNominalFlow) {
  // Defaults: 2 bar at 100 L/min. Exact regularised value K 2e5 / (4e10 + 2.5e9)^(1/4); it is within
  // the stated 0.25 (dp_t/dp)^2 = 1.56 % (plus 5e-5 rounding of K_h) of the turbulent 100 L/min.
  const auto p = hose_defaults<double>();
  const double q = hose_outflow(10e6 + 2e5, 10e6, p);
  EXPECT_NEAR(q, p.flow_coefficient * 2e5 / std::pow(4.25e10, 0.25), 1e-15);
  EXPECT_NEAR(q, 100.0e-3 / 60.0, 0.0157 * 100.0e-3 / 60.0);
  EXPECT_LT(q, 100.0e-3 / 60.0);
  // At 100 bar the regularisation error is 0.25 (5e4/1e7)^2 = 6e-6.
  EXPECT_NEAR(hose_outflow(1e7, 0.0, p), p.flow_coefficient * std::sqrt(1e7), 1e-5 * p.flow_coefficient * std::sqrt(1e7));
  EXPECT_EQ(hose_outflow(5e6, 5e6, p), 0.0);
  EXPECT_NEAR(hose_outflow(5e6, 5e6 + 2e5, p), -q, 1e-15);
  // Laminar near zero: slope K / sqrt(dp_t).
  ceres::Jet<double, 1> dp(0.0, 0);
  HoseParams<ceres::Jet<double, 1>> pj{ceres::Jet<double, 1>(p.volume), ceres::Jet<double, 1>(p.bulk_modulus),
                                       ceres::Jet<double, 1>(p.flow_coefficient)};
  const auto qj = hose_outflow(dp, ceres::Jet<double, 1>(0.0), pj);
  EXPECT_NEAR(qj.v[0], p.flow_coefficient / std::sqrt(5e4), 1e-15);
}

TEST(Hose, PressureDropInvertsOutflow) {
  const auto p = hose_defaults<double>();
  for (double q : {-3e-3, -1e-4, -1e-7, 0.0, 1e-8, 2e-6, 5e-5, 1.6667e-3, 4e-3}) {
    const double dp = hose_pressure_drop(q, p);
    EXPECT_NEAR(hose_outflow(dp, 0.0, p), q, 1e-12 * (1e-6 + std::abs(q))) << q;
  }
}

TEST(Hose, TableAndDefaults) {
  EXPECT_EQ(std::string(kHoseParameters[0].name), "volume");
  for (const auto& row : kHoseParameters) {
    EXPECT_LE(row.lower, row.default_value) << row.name;
    EXPECT_GE(row.upper, row.default_value) << row.name;
    EXPECT_GT(row.scale, 0.0) << row.name;
  }
  // Default volume = pi/4 · 0.019^2 · 3 m = 8.505e-4 m^3 (the stated hose).
  EXPECT_NEAR(hose_defaults<double>().volume, M_PI / 4.0 * 0.019 * 0.019 * 3.0, 1e-6);
}

TEST(Hose, DerivativesMatchFiniteDifferencesOnGrid) {
  auto f = [](const auto* in, auto* out) {
    using T = std::decay_t<decltype(in[0])>;
    HoseParams<T> q{in[4], in[5], in[6]};  // dp_t = 5e4 Pa, HoseSmoothing{}
    const T q_out = hose_outflow(in[0], in[1], q);
    out[0] = q_out;
    out[1] = hose_pressure_rate(in[2], q_out, q);
    out[2] = hose_pressure_drop(in[3], q);
  };
  for (double ph : {0.0, 1e5, 5e6, 2e7}) {
    for (double dp : {-3e5, -500.0, 0.0, 200.0, 4e4, 1e5}) {
      for (double qd : {-2e-3, 0.0, 3e-6, 1e-3}) {
        const std::array<double, 7> in{ph + dp, ph, 1e-3, qd, 8.5e-4, 7e8, 3.727e-6};
        // Pressure scale 1e4 Pa: FD step 1e-2 Pa, well above the cancellation error of p_h - p_c at 20 MPa
        // (2e7 · 1e-16 = 2e-9 Pa) and well below the laminar width dp_t = 5e4 Pa.
        const std::array<double, 7> scale{1e4, 1e4, 1e-4, 1e-6, 1e-4, 1e8, 1e-6};
        hydroid::testing::expect_derivatives_match<7>(f, in, scale, 3,
                                                      "ph=" + std::to_string(ph) + " dp=" + std::to_string(dp));
      }
    }
  }
}

}  // namespace
}  // namespace hydroid
