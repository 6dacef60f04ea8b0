// One registration per system (docs/simulation.md "Adding a system"): each ident/systems/NAME.cc
// is found by the simulation registry and, when it registers a fit, by the system-fit registry,
// without this test naming any registration symbol (the generated builtin_systems.cc keeps them
// linked from the static library).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "ident/core/input_error.h"
#include "ident/diagnosis/diagnose.h"
#include "ident/simulation/system_registry.h"
#include "ident/system_fit/system_fit.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;

TEST(Registration, EverySystemFileIsRegisteredForSimulation) {
  EXPECT_EQ(builtin_system_anchors(), 4u);  // ident/systems/{actuator,boom,table,valve_bench}.cc
  std::vector<std::string> names;
  for (const SystemEntry* e : registered_systems()) names.push_back(e->name);
  EXPECT_EQ(names, (std::vector<std::string>{"actuator", "boom", "table", "valve_bench"}));
}

TEST(Registration, FittedSystemsShareTheirDeclarationWithTheSimulationEntry) {
  EXPECT_EQ(system_fit::registered_system_fit_names(), "actuator, boom");
  for (const std::string name : {"actuator", "boom"}) {
    const system_fit::SystemFitEntry* fit = system_fit::find_system_fit(name);
    const SystemEntry* simulation = find_system(name);
    ASSERT_NE(fit, nullptr) << name;
    ASSERT_NE(simulation, nullptr) << name;
    EXPECT_EQ(&fit->declaration(), &simulation->declaration()) << name;
    EXPECT_EQ(fit->declaration().name, name);
  }
  EXPECT_EQ(system_fit::find_system_fit("table"), nullptr);  // simulated only
}

TEST(Registration, DiagnosisNamesTheFittedSystemsForAnotherOne) {
  system_fit::SystemFitSetup setup;
  setup.options.system = "table";
  setup.validation.resize(1);
  try {
    diagnosis::diagnose(setup, diagnosis::DiagnoseOptions{});
    FAIL() << "diagnose accepted a system without a fit registration";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("supports the fitted systems (actuator, boom), not 'table'"));
  }
}

}  // namespace
}  // namespace hydroid
