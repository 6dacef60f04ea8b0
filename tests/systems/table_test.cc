// Tests of models/systems/table.h: the seven-actuator shaking table (paper Sec. 3.4, Fig. 13).
#include "models/systems/table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "models/system/rk4.h"

namespace hydroid {
namespace {

constexpr double kBar = 1e5;
using Tb = TableSystem;
using A = ActuatorSystem;

template <typename S>
std::vector<double> defaults() {
  std::vector<double> p;
  for (const auto& row : S::declaration().parameters) p.push_back(row.default_value);
  return p;
}

template <typename S>
EffectSet all_effects() {
  EffectSet e;
  for (const auto& info : S::declaration().effects) e.set(info.effect);
  return e;
}

InputTable inputs(const std::vector<double>& time, const std::vector<std::vector<double>>& columns,
                  const std::vector<std::string>& names) {
  InputTable t(names, time, columns);
  EXPECT_EQ(t.Finalize(), "");
  return t;
}

TEST(TableSystem, DeclarationIsConsistent) {
  const auto& d = Tb::declaration();
  EXPECT_EQ(d.Validate(), "");
  EXPECT_EQ(d.states.size(), std::size_t(Tb::kStates));
  EXPECT_EQ(d.outputs.size(), std::size_t(Tb::kOutputs));
  EXPECT_EQ(d.parameters.size(), std::size_t(Tb::kParameters));
  EXPECT_EQ(d.state_index("pA5"), std::size_t(4 * Tb::kPerActuator + Tb::kP1));
  EXPECT_EQ(d.state_index("table.yx"), std::size_t(Tb::kPose));
  EXPECT_EQ(d.output_index("y5"), std::size_t(4 * Tb::kPerActuatorOutputs + Tb::kOutY));
  EXPECT_EQ(d.output_index("pS"), std::size_t(Tb::kOutPS));
  EXPECT_EQ(d.parameter_index("table.mass"), std::size_t(A::kMt));
  EXPECT_EQ(d.parameter_index("table.gravity"), std::size_t(Tb::kGravity));
  EXPECT_EQ(d.parameters[A::kMt].default_value, 23000.0);
}

// At u = 0 with gravity the vertical actuators carry W/4 each: p1 - p2 = Mt g / (4 A) = 44.4 bar,
// the horizontal ones are balanced; pressures and accelerations are steady. (With the valves at
// null the verticals creep at the leakage + bleed velocity, which the initial state includes.)
TEST(TableSystem, InitialStateCarriesTheWeight) {
  const auto p = defaults<Tb>();
  for (bool compliant : {false, true}) {
    EffectSet e = all_effects<Tb>();
    e.set(Effect::mount_compliance, compliant);
    const Tb sys(e);
    const std::vector<double> time{0.0, 1e-3};
    const InputTable table = inputs(time, std::vector<std::vector<double>>(7, {0.0}),
                                    {"u1", "u2", "u3", "u4", "u5", "u6", "u7"});
    std::vector<double> x(Tb::kStates), dx(Tb::kStates);
    sys.initial_state(0.0, p.data(), InputSource<double>(table), x.data());
    sys.derivatives(0.0, x.data(), p.data(), InputSource<double>(table), dx.data());
    const double dp_weight = 23000.0 * 9.81 / 4 / 127e-4;
    for (int i = 0; i < 7; ++i) {
      const double dp = x[i * Tb::kPerActuator + Tb::kP1] - x[i * Tb::kPerActuator + Tb::kP2];
      // Friction at the creep velocity adds Fc/A = 0.4 bar at most to the verticals' split.
      EXPECT_NEAR(dp, i < 4 ? dp_weight : 0.0, i < 4 ? 0.5 * kBar : 1.0) << "actuator " << i + 1;
    }
    const auto& d = Tb::declaration();
    for (int i = 0; i < Tb::kStates; ++i) {
      const std::string& n = d.states[i].name;
      const bool position = n.find("ya") != std::string::npos && n.find("dot") == std::string::npos;
      const bool pose = i >= Tb::kPose && i < Tb::kPoseRate;
      if (position || pose || i == Tb::kVa) continue;  // creep: positions move at the steady rate
      EXPECT_NEAR(dx[i] / d.states[i].scale, 0.0, 1e-6) << n << " compliant " << compliant;
    }
    EXPECT_LT(std::abs(x[Tb::kPoseRate + 2]), 0.02);  // creep < 2 cm/s
    EXPECT_NEAR(x[Tb::kPoseRate + 0], 0.0, 1e-15);  // no x creep (horizontal actuators balanced)
  }
}

// Actuators 5 and 6 driven together move the table in x; each sees half the table mass, so actuator
// 5 in the table must reproduce the single `actuator` system with table.mass_share = Mt/2 (two
// different paths: J^T, M^-1, J vs. the share). Supply drop off (the accumulators differ in size).
TEST(TableSystem, SymmetricXMotionMatchesTheSingleActuator) {
  EffectSet e = all_effects<Tb>();
  e.set(Effect::supply_pressure_drop, false);
  const Tb table_sys(e);
  const A actuator_sys(e);
  auto pt = defaults<Tb>();
  auto pa = defaults<A>();
  ASSERT_EQ(pa[A::kMt], 11500.0);
  std::vector<double> time, u, zero(1, 0.0);
  for (int k = 0; k <= 300; ++k) {
    time.push_back(k * 1e-3);
    u.push_back(0.5 * std::sin(2 * M_PI * 5 * k * 1e-3));
  }
  const InputTable tin = inputs(time, {zero, zero, zero, zero, u, u, zero}, {"u1", "u2", "u3", "u4", "u5", "u6", "u7"});
  const InputTable ain = inputs(time, {u}, {"u"});
  Rk4Options o;
  o.max_step = 2e-5;
  o.record_states = true;
  Trajectory<double> tt, at;
  ASSERT_TRUE(simulate_rk4(table_sys, pt.data(), InputSource<double>(tin), time, o, &tt).ok);
  ASSERT_TRUE(simulate_rk4(actuator_sys, pa.data(), InputSource<double>(ain), time, o, &at).ok);
  const auto& d = Tb::declaration();
  const std::size_t y5 = d.output_index("y5"), f5 = d.output_index("F5"), pa5 = d.output_index("pA5");
  const std::size_t yx = d.output_index("table.yx"), jz = d.output_index("table.jz");
  double y_amp = 0, err_y = 0, err_f = 0, err_p = 0, yaw = 0, x_amp = 0, err_x = 0;
  for (std::size_t k = 0; k < tt.samples(); ++k) {
    y_amp = std::max(y_amp, std::abs(at.output(k, A::kOutY)));
    err_y = std::max(err_y, std::abs(tt.output(k, y5) - at.output(k, A::kOutY)));
    err_f = std::max(err_f, std::abs(tt.output(k, f5) - at.output(k, A::kOutF)));
    err_p = std::max(err_p, std::abs(tt.output(k, pa5) - at.output(k, A::kOutPA)));
    yaw = std::max(yaw, std::abs(tt.output(k, jz)));
    // Actuator 5 pushes -x: table x = -yt of actuator 5 (the single actuator's table.yt state).
    x_amp = std::max(x_amp, std::abs(tt.output(k, yx)));
    err_x = std::max(err_x, std::abs(tt.output(k, yx) + at.state(k, A::kYt)));
  }
  EXPECT_GT(y_amp, 5e-3);
  // Same equations in a different arrangement: agreement to round-off (1e-9 relative of the signal).
  EXPECT_LT(err_y, 1e-9 * y_amp + 1e-12);
  EXPECT_LT(err_f, 1e-3);     // N, of ~1e5
  EXPECT_LT(err_p, 1e-2);     // Pa, of ~1e7
  EXPECT_LT(yaw, 1e-12);      // symmetric: no yaw
  EXPECT_GT(x_amp, 1e-3);     // and the table does move in x,
  EXPECT_LT(err_x, 1e-9 * x_amp + 1e-12);  // by -yt of the single actuator
}

}  // namespace
}  // namespace hydroid
