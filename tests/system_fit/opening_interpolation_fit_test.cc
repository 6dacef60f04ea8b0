// The boom's "opening_interpolation" structure option (issue 14 item 6): data made with straight-line
// opening tables (as a Simulink 1-D lookup table interpolates; Rosenbrock reference, fit_data.h) are
// fitted to the noise floor with "linear" and the parameters recovered within their standard errors,
// while the default monotone cubic leaves a misfit (asserted as a figure); the choice reaches the
// parameter file and `hydroid simulate`'s system, and bad choices are located errors.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "ident/simulation/simulate_experiment.h"
#include "ident/system_fit/system_fitter.h"
#include "models/systems/boom.h"
#include "tests/testing/fit_data.h"
#include "tests/testing/synthetic_case.h"

namespace hydroid::system_fit {
namespace {

using ::testing::HasSubstr;

const StructureChoices kLinear{{"opening_interpolation", "linear"}};

std::vector<double> truth_parameters() {
  const SystemDeclaration& d = BoomSystem::declaration();
  std::vector<double> p;
  for (const auto& row : d.parameters) p.push_back(row.default_value);
  p[d.parameter_index("valve.nominal_flow_PA")] = 7.0e-4;
  p[d.parameter_index("valve.nominal_flow_PB")] = 6.4e-4;
  return p;
}

/// Open loop, 3 s at 250 Hz, a multisine command of peak ~0.55: the spool crosses the tables' knots
/// at +-0.2, +-0.4 and +-0.5 many times, where straight lines and the cubic differ most.
Experiment linear_table_record(unsigned seed) {
  testing::SyntheticSpec spec;
  spec.label = "linear tables";
  spec.time = testing::uniform_time(3.0, 250.0);
  spec.inputs["u"] = testing::multisine(spec.time, {0.7, 1.9, 3.7}, 0.2, seed, false);
  spec.inputs["pS"] = {2.0e7};
  spec.inputs["pT"] = {2.0e5};
  spec.outputs = {"y", "pA", "pB"};
  spec.noise = {{"y", 2e-5}, {"pA", 5e3}, {"pB", 5e3}};
  spec.seed = seed;
  return testing::make_synthetic(BoomSystem(EffectSet{}, "open_loop", kLinear), truth_parameters(), spec);
}

SystemFitSetup linear_table_setup(const StructureChoices& structure) {
  SystemFitSetup s;
  s.options.system = "boom";
  s.options.mode = "open_loop";
  s.options.structure = structure;
  s.options.constant_inputs = {{"pS", 2.0e7}, {"pT", 2.0e5}};
  s.estimation = {linear_table_record(31)};
  for (const char* flow : {"valve.nominal_flow_PA", "valve.nominal_flow_PB"})
    s.parameters.push_back(diagnosis::testing::free_parameter(flow, 6.667e-4, 3e-4, 1.5e-3));
  s.signals = {signal_spec("y", 2e-5), signal_spec("pA", 5e3), signal_spec("pB", 5e3)};
  s.solver.max_iterations = 40;
  return s;
}

TEST(OpeningInterpolationFit, LinearTablesFittedWithLinearNotWithTheCubic) {
  const SystemFitOutcome linear = run_system_fit(linear_table_setup(kLinear));
  const SystemFitOutcome cubic = run_system_fit(linear_table_setup({}));
  std::cout << format_system_fit_summary(linear);
  ASSERT_TRUE(linear.result.success) << linear.result.message;
  ASSERT_TRUE(cubic.result.success) << cubic.result.message;
  const SystemDeclaration& d = BoomSystem::declaration();
  const std::vector<double> truth = truth_parameters();
  for (std::size_t b = 0; b < linear.result.free_names.size(); ++b) {
    const std::string& name = linear.result.free_names[b];
    const std::size_t i = d.parameter_index(name);
    ASSERT_TRUE(linear.result.standard_error[b].has_value());
    const double se = *linear.result.standard_error[b];
    std::cout << name << ": linear " << linear.result.estimate[i] << " (" << (linear.result.estimate[i] - truth[i]) / se
              << " se), cubic " << cubic.result.estimate[i] << " (" << (cubic.result.estimate[i] - truth[i]) / se
              << " se), truth " << truth[i] << ", se " << se << "\n";
    EXPECT_LT(std::abs(linear.result.estimate[i] - truth[i]), 4.0 * se) << name;
  }
  std::cout << "residual variance (sigma^2): linear " << linear.result.residual_variance << ", monotone cubic "
            << cubic.result.residual_variance << "\n";
  EXPECT_NEAR(linear.result.residual_variance, 1.0, 0.15);
  // The cubic between the knots is not what made the data: a misfit several times the noise.
  EXPECT_GT(cubic.result.residual_variance, 3.0);
}

TEST(OpeningInterpolationFit, ChoiceReachesTheParameterFileAndSimulate) {
  const SystemFitOutcome out = run_system_fit(linear_table_setup(kLinear));
  ASSERT_TRUE(out.result.success);
  ParameterSet written = to_parameter_set(out);
  EXPECT_EQ(written.structure, kLinear);
  written.datasets.clear();  // synthesised in memory: no file to hash
  // Read back as `hydroid simulate` reads it, the system is built with linear tables and reproduces
  // the fit's own prediction.
  const ParameterSet set = parameter_set_from_text(parameter_set_text(written), "fit.params.json");
  EXPECT_EQ(set.structure, kLinear);
  const std::unique_ptr<SimulatedSystem> system = system_for(set, "open_loop");
  EXPECT_EQ(system->structure(), kLinear);
  Experiment input = out.job.estimation.front();
  for (const auto& [name, value] : std::map<std::string, double>{{"pS", 2.0e7}, {"pT", 2.0e5}}) {
    Signal s;
    s.name = name;
    s.si_unit = "Pa";
    s.values.assign(input.time.size(), value);
    input.signals.push_back(s);
  }
  SimulationOptions options;
  options.step = out.report.step;
  const SimulationResult simulated =
      simulate_experiment(*system, flat_parameters(system->declaration(), set, false), input, options);
  ASSERT_TRUE(simulated.report.status.ok) << simulated.report.status.message;
  fit::SignalSpec pA_spec;
  pA_spec.name = "pA";
  const fit::SignalComparison fitted = out.job.model->compare(out.job.estimation.front(), pA_spec, out.result.estimate);
  const Signal* pA = simulated.experiment.find("pA");
  ASSERT_NE(pA, nullptr);
  double largest = 0.0;
  for (std::size_t k = 0; k < fitted.predicted.size(); ++k) largest = std::max(largest, std::abs(pA->values[k] - fitted.predicted[k]));
  EXPECT_LT(largest, 1.0);  // [Pa]: the same model at the same step, to rounding
  // The default written explicitly.
  const ParameterSet cubic = to_parameter_set(run_system_fit(linear_table_setup({})));
  EXPECT_EQ(cubic.structure.at("opening_interpolation"), "monotone_cubic");
}

TEST(OpeningInterpolationFit, BadChoicesAreLocated) {
  // The model options of a configuration: {"model": "system", "options": {...}}.
  auto parse = [](const std::string& options) {
    const std::string text = "{\"options\": " + options + "}";
    return parse_system_fit_options(nlohmann::json::parse(text)["options"], JsonDocument(text, "cfg.json"));
  };
  try {
    parse(R"({"system": "boom",
 "opening_interpolation": "lineer"})");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cfg.json:2:"));
    EXPECT_THAT(e.what(), HasSubstr("/options/opening_interpolation"));
    EXPECT_THAT(e.what(), HasSubstr("unknown opening_interpolation \"lineer\" (did you mean \"linear\"?)"));
  }
  try {
    parse(R"({"system": "actuator", "opening_interpolation": "linear"})");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/options/opening_interpolation"));
    EXPECT_THAT(e.what(), HasSubstr("unknown system-fit option \"opening_interpolation\""));
  }
  EXPECT_EQ(parse(R"({"system": "boom", "opening_interpolation": "linear"})").structure, kLinear);
  // A parameter file with an unknown choice: `hydroid simulate` names the file.
  ParameterSet set = parameter_set_from_text(
      R"({"hydroid_parameter_file": 1, "model": "boom", "structure": {"opening_interpolation": "spline"},
          "parameters": {}})",
      "bad.params.json");
  try {
    system_for(set, "");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.params.json"));
    EXPECT_THAT(e.what(), HasSubstr("opening_interpolation 'spline' is not one of: monotone_cubic, linear"));
  }
}

}  // namespace
}  // namespace hydroid::system_fit
