// Tests of models/accumulator/accumulator.h (paper eqs. (20)-(24)).
#include "models/accumulator/accumulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/support/derivative_check.h"

namespace hydroid {
namespace {

constexpr double kBar = 1e5;

TEST(Accumulator, PressureAtKnownVolumes) {
  const auto p = accumulator_defaults<double>();
  const double Vs = full_gas_volume(p);
  EXPECT_NEAR(Vs, 180.0 / 275.0 * 0.1, 1e-15);  // eq. (21): 65.45 l
  EXPECT_NEAR(accumulator_pressure(Vs, p), 275 * kBar, 1e-6);
  // Gas expanded by 10 %: pa = Ps / 1.1^1.6 = 275 / 1.16477 = 236.10 bar.
  EXPECT_NEAR(accumulator_pressure(1.1 * Vs, p), 275 * kBar / std::pow(1.1, 1.6), 1e-6);
  EXPECT_NEAR(accumulator_pressure(1.1 * Vs, p) / kBar, 236.1046, 1e-3);  // 1.1^1.6 = 1.164739
  // Isothermal limit n = 1: at the full accumulator volume V0 the gas is back at its precharge P0.
  auto q = p;
  q.polytropic_index = 1.0;
  EXPECT_NEAR(accumulator_pressure(q.accumulator_volume, q), q.precharge_pressure, 1e-6);
}

TEST(Accumulator, FlowBalanceCases) {
  const auto p = accumulator_defaults<double>();
  const double Vs = full_gas_volume(p), Qp = p.pump_flow;
  // Full, demand below the pump flow: the pump delivers exactly the demand (reconstructed eq. 23).
  // Residual creep sp(q_d - Qp) = eps^2 / (4 * 5e-3) = 5e-9 m^3/s.
  EXPECT_NEAR(accumulator_volume_derivative(Vs, 0.5 * Qp, p), 0.0, 1e-8);
  EXPECT_NEAR(pump_delivery(Vs, 0.5 * Qp, p), 0.5 * Qp, 1e-8);
  // Demand above the pump flow: the pump delivers Qp, the accumulator the rest (eq. 24).
  EXPECT_NEAR(accumulator_volume_derivative(Vs, 1.5 * Qp, p), 0.5 * Qp, 1e-8);
  EXPECT_NEAR(pump_delivery(Vs, 1.5 * Qp, p), Qp, 1e-8);
  // Partly discharged, demand below pump flow: recharged at the surplus.
  EXPECT_NEAR(accumulator_volume_derivative(Vs + 0.01, 0.2 * Qp, p), -0.8 * Qp, 1e-8);
  EXPECT_NEAR(pump_delivery(Vs + 0.01, 0.2 * Qp, p), Qp, 1e-8);
}

// Integrate a demand pulse: 2 Qp for 1 s then 0.5 Qp. The gas expands by Qp * 1 s, then recharges at
// 0.5 Qp and stops at Vs (never below it by more than the creep bound).
TEST(Accumulator, DischargeAndRechargeStopsAtFull) {
  const auto p = accumulator_defaults<double>();
  const double Vs = full_gas_volume(p), Qp = p.pump_flow, h = 1e-3;
  double va = Vs, t = 0;
  double va_max = va, va_min = va;
  while (t < 4.0 - 1e-12) {
    const double demand = t < 1.0 ? 2 * Qp : 0.5 * Qp;
    auto f = [&](double v) { return accumulator_volume_derivative(v, demand, p); };
    const double k1 = f(va), k2 = f(va + h / 2 * k1), k3 = f(va + h / 2 * k2), k4 = f(va + h * k3);
    va += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t += h;
    va_max = std::max(va_max, va);
    va_min = std::min(va_min, va);
  }
  EXPECT_NEAR(va_max - Vs, Qp * 1.0, 1e-6);  // 10 l removed
  EXPECT_GE(va_min, Vs - 1e-9);
  EXPECT_NEAR(va, Vs, 2e-6);                    // recharge ends at Vs (within the gate band, << w_v)
  EXPECT_NEAR(accumulator_pressure(va_max, p) / kBar, 275.0 * std::pow(Vs / (Vs + 0.01), 1.6), 1e-3);
}

TEST(Accumulator, DerivativesMatchFiniteDifferencesOnGrid) {
  const auto p0 = accumulator_defaults<double>();
  const double Vs = full_gas_volume(p0);
  for (double dva : {-1e-3, 0.0, 5e-5, 1e-4, 0.01}) {
    for (double demand : {0.0, 0.5 * p0.pump_flow, p0.pump_flow, 2 * p0.pump_flow}) {
      auto f = [&](const auto* in, auto* out) {
        using T = std::remove_const_t<std::remove_pointer_t<decltype(in)>>;
        AccumulatorParams<T> p{in[2], in[3], in[4], in[5], in[6]};
        out[0] = accumulator_pressure(in[0], p);
        // + demand: va_dot is compared on the scale of the flows it balances (1e-3 m^3/s). Where the
        // accumulator is full and idle va_dot ~ 1e-9 m^3/s, and FD round-off of the smooth positive
        // part's cancellation would otherwise be compared with itself.
        out[1] = accumulator_volume_derivative(in[0], in[1], p) + in[1];
      };
      // Gate switches (dva = 0, w_v) are C^1 with a curvature jump 6 surplus / w_v^2: a central
      // difference there errs by ~ 1.5 surplus (h dVs/dx)^2 / (w_v^2 h), i.e. O(h). A parameter step of
      // 1e-6 * Ps moves Vs by 6.5e-8 m^3 (6.5e-4 w_v), which is too coarse at the switch; there all
      // scales (hence steps and the reference) are taken 1e-5 times smaller. Tolerance 1e-4.
      const bool at_switch = dva == 0.0 || dva == 1e-4;
      const double k = at_switch ? 1e-5 : 1.0;
      testing::expect_derivatives_match<7>(
          f, {Vs + dva, demand, p0.supply_pressure, p0.accumulator_volume, p0.precharge_pressure,
              p0.polytropic_index, p0.pump_flow},
          {k * 1e-4, k * 1e-3, k * 1e7, k * 0.1, k * 1e7, k * 1.0, k * 1e-2}, 2,
          "dva " + std::to_string(dva) + " q " + std::to_string(demand), 1e-4);
    }
  }
}

}  // namespace
}  // namespace hydroid
