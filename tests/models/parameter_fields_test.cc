// Tests of models/core/parameter_fields.h and of the one component convention it states, over every
// component header: the field list and the table agree (also static_assert-ed in each header), the
// defaults come from the table, a block and a flat vector fill the fields in table order, and no
// table row is a fixed constant (those live in the components' Smoothing structs).

#include "models/core/parameter_fields.h"

#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <iterator>
#include <string>

#include "models/accumulator/accumulator.h"
#include "models/control/p_controller.h"
#include "models/cylinder/differential_cylinder.h"
#include "models/cylinder/symmetric_cylinder.h"
#include "models/friction/friction.h"
#include "models/friction/lugre.h"
#include "models/hose/hose.h"
#include "models/mechanics/actuator_compliance.h"
#include "models/mechanics/boom_mechanism.h"
#include "models/mechanics/joint_friction.h"
#include "models/mechanics/table_geometry.h"
#include "models/valve/directional_valve.h"
#include "models/valve/servovalve.h"
#include "models/valve/valve_dynamics.h"

namespace hydroid {
namespace {

template <typename Params, std::size_t N>
void expect_component_convention(const ParameterFields<Params, double, N>& fields, const ParameterInfo (&table)[N],
                                 const Params& defaults, const std::string& component) {
  EXPECT_TRUE(fields_match_table(fields, table)) << component;
  const std::array<double, N> at_defaults = params_to_block(fields, defaults);
  std::array<double, N> block{};
  std::array<double, 2 * N> vector{};
  std::array<std::size_t, N> index{};
  for (std::size_t i = 0; i < N; ++i) {
    const ParameterInfo& row = table[i];
    EXPECT_EQ(std::string(fields[i].name), row.name) << component;
    EXPECT_EQ(at_defaults[i], row.default_value) << component << "." << row.name;
    // A parameter has a range: a row with lower == upper would be a fixed constant in the table.
    EXPECT_LT(row.lower, row.upper) << component << "." << row.name;
    EXPECT_LE(row.lower, row.default_value) << component << "." << row.name;
    EXPECT_GE(row.upper, row.default_value) << component << "." << row.name;
    EXPECT_GT(row.scale, 0.0) << component << "." << row.name;
    block[i] = 1.0 + static_cast<double>(i);
    index[i] = 2 * (N - 1 - i) + 1;  // reversed and interleaved, as a system's flat vector may hold them
    vector[index[i]] = block[i];
  }
  EXPECT_EQ(params_to_block(fields, params_from_block(fields, block.data())), block) << component;
  EXPECT_EQ(params_to_block(fields, params_from_vector(fields, vector.data(), index)), block) << component;
}

TEST(ParameterFields, EveryComponentFollowsTheConvention) {
  expect_component_convention(kAccumulatorFields<double>, kAccumulatorParameters, accumulator_defaults<double>(),
                              "accumulator");
  expect_component_convention(kPControllerFields<double>, kPControllerParameters, p_controller_defaults<double>(),
                              "p_controller");
  expect_component_convention(kDifferentialCylinderFields<double>, kDifferentialCylinderParameters,
                              differential_cylinder_defaults<double>(), "differential_cylinder");
  expect_component_convention(kSymmetricCylinderFields<double>, kSymmetricCylinderParameters,
                              symmetric_cylinder_defaults<double>(), "symmetric_cylinder");
  expect_component_convention(kFrictionFields<double>, kFrictionParameters, friction_defaults<double>(), "friction");
  expect_component_convention(kLuGreFields<double>, kLuGreParameters, lugre_defaults<double>(), "lugre");
  expect_component_convention(kHoseFields<double>, kHoseParameters, hose_defaults<double>(), "hose");
  expect_component_convention(kActuatorComplianceFields<double>, kActuatorComplianceParameters,
                              actuator_compliance_defaults<double>(), "actuator_compliance");
  expect_component_convention(kBoomMechanismFields<double>, kBoomMechanismParameters,
                              boom_mechanism_defaults<double>(), "boom_mechanism");
  expect_component_convention(kJointFrictionFields<double>, kJointFrictionParameters,
                              joint_friction_defaults<double>(), "joint_friction");
  expect_component_convention(kTableFields<double>, kTableParameters, table_defaults<double>(), "table_geometry");
  expect_component_convention(kDirectionalValveFields<double>, kDirectionalValveParameters,
                              directional_valve_defaults<double>(), "directional_valve");
  expect_component_convention(kServovalveFields<double>, kServovalveParameters, servovalve_defaults<double>(),
                              "servovalve");
  expect_component_convention(kValveDynamicsFields<double>, kValveDynamicsParameters,
                              valve_dynamics_defaults<double>(kValveDynamicsParameters), "valve_dynamics (paper)");
  expect_component_convention(kValveDynamicsFields<double>, kReportValveDynamicsParameters,
                              valve_dynamics_defaults<double>(kReportValveDynamicsParameters),
                              "valve_dynamics (report)");
}

TEST(ParameterFields, AMisnamedOrMisorderedTableIsRefused) {
  struct Two {
    double first;
    double second;
  };
  constexpr ParameterFields<Two, double, 2> fields = {HYDROID_FIELD(Two, first), HYDROID_FIELD(Two, second)};
  static constexpr ParameterInfo in_order[] = {{"first", "a", "-", 1.0, 0.0, 2.0, 1.0, "test", "first"},
                                               {"second", "b", "-", 1.0, 0.0, 2.0, 1.0, "test", "second"}};
  static constexpr ParameterInfo swapped[] = {in_order[1], in_order[0]};
  static constexpr ParameterInfo prefixed[] = {{"two_first", "a", "-", 1.0, 0.0, 2.0, 1.0, "test", "first"},
                                               in_order[1]};
  static constexpr ParameterInfo one_short[] = {in_order[0]};
  static_assert(fields_match_table(fields, in_order));
  static_assert(!fields_match_table(fields, swapped));
  static_assert(!fields_match_table(fields, prefixed));
  static_assert(!fields_match_table(fields, one_short));
  EXPECT_STREQ(fields[1].name, "second");
}

}  // namespace
}  // namespace hydroid
