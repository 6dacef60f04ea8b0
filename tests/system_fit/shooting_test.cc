// The pieces of whole-system fits on the toy system: the shooting block's Jet Jacobian against
// central differences (single-shooting and multiple-shooting blocks), divergence handling, the
// step rule at the bound corners, the automatic method choice, configuration errors.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "ident/core/json_document.h"
#include "ident/system_fit/system_fitter.h"
#include "tests/system_fit/toy_cylinder.h"
#include "tests/testing/fit_data.h"

namespace hydroid::system_fit {
namespace {

using testing::ToyCylinder;
using ::testing::HasSubstr;

const EffectSet kEffects{Effect::coulomb_friction, Effect::internal_leakage};

std::vector<double> defaults() {
  std::vector<double> p;
  for (const auto& row : ToyCylinder::declaration().parameters) p.push_back(row.default_value);
  return p;
}

PreparedExperiment toy_data(double duration, unsigned seed) {
  testing::SyntheticSpec spec;
  spec.label = "toy";
  spec.time = testing::uniform_time(duration, 2000.0);
  spec.inputs["u"] = testing::multisine(spec.time, {1.3, 7.0, 29.0, 71.0}, 0.05, seed);
  spec.inputs["pS"] = std::vector<double>(spec.time.size(), 10e6);
  spec.outputs = {"y", "pA", "pB"};
  spec.noise = {{"y", 2e-5}, {"pA", 5e4}, {"pB", 5e4}};
  spec.seed = seed;
  const ToyCylinder system(kEffects);
  const Experiment e = testing::make_synthetic(system, defaults(), spec);
  SystemFitOptions options;
  return prepare_experiment(ToyCylinder::declaration(), e, options,
                            {signal_spec("y", 2e-5), signal_spec("pA", 5e4), signal_spec("pB", 5e4)}, {}, JsonDocument(), "");
}

BlockMap map_of(const std::vector<std::string>& names) {
  BlockMap m;
  for (const auto& n : names) {
    const std::size_t i = ToyCylinder::declaration().parameter_index(n);
    m.parameter.push_back(i);
    m.scale.push_back(ToyCylinder::declaration().parameters[i].scale);
  }
  return m;
}

// Jacobian of a block by Jets vs central differences of its residuals (double runs). Step 1e-6 in
// scaled units (parameters and states are O(1) there): truncation error O(h^2 f''') ~ 1e-12 and
// rounding error ~ eps |r| / h ~ 1e-10 |r|, so 1e-6 of the column norm is a safe bound.
void expect_jacobian_matches(const ShootingCost<ToyCylinder>& cost, std::vector<std::vector<double>> blocks) {
  const int m = cost.num_residuals();
  const auto& sizes = cost.parameter_block_sizes();
  std::vector<const double*> p;
  for (auto& b : blocks) p.push_back(b.data());
  std::vector<double> r(static_cast<std::size_t>(m));
  std::vector<std::vector<double>> j(blocks.size());
  std::vector<double*> jp;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    j[b].resize(static_cast<std::size_t>(m * sizes[b]));
    jp.push_back(j[b].data());
  }
  ASSERT_TRUE(cost.Evaluate(p.data(), r.data(), jp.data()));
  std::vector<double> plain(static_cast<std::size_t>(m));
  ASSERT_TRUE(cost.Evaluate(p.data(), plain.data(), nullptr));
  for (int k = 0; k < m; ++k) ASSERT_NEAR(r[k], plain[k], 1e-9 * (1.0 + std::abs(plain[k])));  // same residuals both ways
  const double h = 1e-6;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    for (int c = 0; c < sizes[b]; ++c) {
      std::vector<double> up(static_cast<std::size_t>(m)), down(static_cast<std::size_t>(m));
      const double keep = blocks[b][static_cast<std::size_t>(c)];
      blocks[b][static_cast<std::size_t>(c)] = keep + h;
      cost.Evaluate(p.data(), up.data(), nullptr);
      blocks[b][static_cast<std::size_t>(c)] = keep - h;
      cost.Evaluate(p.data(), down.data(), nullptr);
      blocks[b][static_cast<std::size_t>(c)] = keep;
      double norm = 0.0, error = 0.0;
      for (int k = 0; k < m; ++k) {
        const double fd = (up[k] - down[k]) / (2.0 * h);
        const double jet = j[b][static_cast<std::size_t>(k * sizes[b] + c)];
        norm += fd * fd;
        error = std::max(error, std::abs(fd - jet));
      }
      EXPECT_LT(error, 1e-6 * std::sqrt(norm) + 1e-12) << "block " << b << " column " << c;
    }
  }
}

TEST(ShootingCost, SingleShootingJacobianMatchesCentralDifferences) {
  const PreparedExperiment data = toy_data(0.2, 3);
  const ToyCylinder system(kEffects);
  const BlockMap map = map_of({"valve.time_constant", "valve.flow_coefficient", "oil.bulk_modulus", "load.mass",
                               "friction.viscous_coefficient", "friction.coulomb_force", "cylinder.leakage_coefficient"});
  std::vector<double> base = defaults();
  std::vector<double> z;
  for (std::size_t b = 0; b < map.size(); ++b) z.push_back(1.3 * base[map.parameter[b]] / map.scale[b] + 0.1);
  ShootingSettings settings;
  settings.rk4.max_step = 5e-4;
  const ShootingCost<ToyCylinder> cost(system, data, 0, data.time.size() - 1, false, false, base, map, settings, nullptr);
  EXPECT_EQ(cost.num_residuals(), static_cast<int>(data.time.size() * 3));
  expect_jacobian_matches(cost, {z});
}

TEST(ShootingCost, MultipleShootingSegmentJacobianMatchesCentralDifferences) {
  const PreparedExperiment data = toy_data(0.2, 4);
  const ToyCylinder system(kEffects);
  const BlockMap map = map_of({"oil.bulk_modulus", "load.mass", "valve.flow_coefficient"});
  std::vector<double> base = defaults();
  std::vector<double> z;
  for (std::size_t b = 0; b < map.size(); ++b) z.push_back(base[map.parameter[b]] / map.scale[b] * 1.1);
  ShootingSettings settings;
  settings.rk4.max_step = 5e-4;
  settings.continuity_tolerance = 1e-3;
  // A middle segment, samples 100..300: start block and next block (state scales).
  const ShootingCost<ToyCylinder> cost(system, data, 100, 300, true, true, base, map, settings, nullptr);
  EXPECT_EQ(cost.num_residuals(), static_cast<int>(200 * 3 + 5));
  const std::vector<double> start{0.01, 0.52, 0.48, 0.1, -0.05}, next{-0.01, 0.49, 0.51, 0.2, 0.1};
  expect_jacobian_matches(cost, {z, start, next});
}

TEST(ShootingCost, DivergenceGivesLargeFiniteResidualsOrARejectedStep) {
  const PreparedExperiment data = toy_data(0.2, 5);
  const ToyCylinder system(kEffects);
  const BlockMap map = map_of({"oil.bulk_modulus", "load.mass"});
  const std::vector<double> base = defaults();
  // B = 3e9 Pa and m = 10 kg: |lambda| ~ 1700 1/s; one RK4 step per 2 ms is |lambda| h = 3.5,
  // outside RK4's stability region: the simulation blows up and the guard stops it.
  const std::vector<double> z{3.0, 1.0};
  ShootingSettings settings;
  settings.rk4.max_step = 0.0;
  settings.rk4.divergence_factor = 1e3;
  PreparedExperiment coarse = data;
  coarse.time.clear();
  for (std::size_t k = 0; k < data.time.size(); k += 4) coarse.time.push_back(data.time[k]);
  for (auto& c : coarse.channels) {
    std::vector<double> m;
    for (std::size_t k = 0; k < c.measured.size(); k += 4) m.push_back(c.measured[k]);
    c.measured = m;
  }
  EvaluationCounters counters;
  const ShootingCost<ToyCylinder> cost(system, coarse, 0, coarse.time.size() - 1, false, false, base, map, settings,
                                       &counters);
  std::vector<double> r(static_cast<std::size_t>(cost.num_residuals())), j(r.size() * 2);
  const double* p[] = {z.data()};
  double* jp[] = {j.data()};
  ASSERT_TRUE(cost.Evaluate(p, r.data(), jp));
  for (double v : r) ASSERT_TRUE(std::isfinite(v));
  for (double v : j) ASSERT_TRUE(std::isfinite(v));
  EXPECT_EQ(r.back(), settings.divergence_residual);  // every sample after the failure
  EXPECT_EQ(counters.diverged, 1);
  ASSERT_TRUE(cost.Evaluate(p, r.data(), nullptr));
  EXPECT_EQ(r.back(), settings.divergence_residual);

  settings.reject_divergence = true;
  const ShootingCost<ToyCylinder> strict(system, coarse, 0, coarse.time.size() - 1, false, false, base, map, settings,
                                         nullptr);
  EXPECT_FALSE(strict.Evaluate(p, r.data(), nullptr));
  EXPECT_FALSE(strict.Evaluate(p, r.data(), jp));
}

TEST(StepRule, StableAtEveryCornerOfTheBounds) {
  const PreparedExperiment data = toy_data(0.1, 6);
  const ToyCylinder system(kEffects);
  const auto& d = ToyCylinder::declaration();
  const std::vector<double> base = defaults();
  std::vector<std::size_t> free{d.parameter_index("oil.bulk_modulus"), d.parameter_index("load.mass"),
                                d.parameter_index("friction.viscous_coefficient")};
  std::vector<double> lower, upper;
  for (std::size_t i : free) {
    lower.push_back(d.parameters[i].lower);
    upper.push_back(d.parameters[i].upper);
  }
  SystemFitOptions options;
  std::complex<double> worst;
  std::string where;
  const double step = worst_case_step(system, base, free, lower, upper, data.inputs, 5e-4, {}, options, &worst, &where);
  // The worst corner is not the oil column's (B high, m low: ~1700 1/s) but the damping pole
  // -(b + Fc / 1 mm/s) / m = -(1e5 + 1e5) / 10 = -2e4 1/s at b's upper and m's lower bound (the
  // regularised Coulomb friction is a damper Fc / eps at v = 0; B at either bound).
  EXPECT_THAT(where, HasSubstr("lo hi"));
  EXPECT_NEAR(std::abs(worst), 2e4, 0.05e4);
  for (int mask = 0; mask < 8; ++mask) {
    std::vector<double> p = base;
    for (int k = 0; k < 3; ++k) p[free[k]] = (mask >> k) & 1 ? upper[k] : lower[k];
    std::vector<double> x(5);
    system.initial_state(0.0, p.data(), InputSource<double>(data.inputs), x.data());
    for (const auto& lambda : system_eigenvalues(system, 0.0, x.data(), p.data(), data.inputs))
      EXPECT_LE(std::abs(lambda) * step, options.stability_limit * (1.0 + 1e-12)) << "corner " << mask;
  }
  // Divisor of the sample period.
  EXPECT_NEAR(5e-4 / step, std::round(5e-4 / step), 1e-9);
}

TEST(MethodChoice, FromRecordLengthStabilityAndDivergence) {
  // A lightly damped pair (zeta = 0.05, wn = 400 rad/s): tau = 1/(zeta wn) = 0.05 s.
  const double wn = 400.0, zeta = 0.05;
  const std::vector<std::complex<double>> eig{{-zeta * wn, wn * std::sqrt(1 - zeta * zeta)},
                                              {-zeta * wn, -wn * std::sqrt(1 - zeta * zeta)},
                                              {-200.0, 0.0},
                                              {0.0, 0.0}};
  const ModeSummary modes = summarise_modes(eig, 0.3);
  EXPECT_NEAR(modes.slowest_lightly_damped, 0.05, 1e-12);
  SystemFitOptions options;  // 50 time constants = 2.5 s
  std::string reason;
  EXPECT_EQ(choose_method(options, modes, 2.0, false, &reason), Method::kSingleShooting);
  EXPECT_THAT(reason, HasSubstr("40.0 <= 50"));
  EXPECT_EQ(choose_method(options, modes, 3.0, false, &reason), Method::kMultipleShooting);
  EXPECT_THAT(reason, HasSubstr("60 > 50"));
  EXPECT_EQ(choose_method(options, modes, 1.0, true, &reason), Method::kMultipleShooting);
  EXPECT_THAT(reason, HasSubstr("diverges"));
  const ModeSummary unstable = summarise_modes({{5.0, 0.0}, {-3.0, 0.0}}, 0.3);
  EXPECT_EQ(choose_method(options, unstable, 1.0, false, &reason), Method::kMultipleShooting);
  EXPECT_THAT(reason, HasSubstr("unstable"));
  options.method = Method::kSingleShooting;
  EXPECT_EQ(choose_method(options, modes, 30.0, true, &reason), Method::kSingleShooting);
  EXPECT_EQ(reason, "as configured");
  // Segments: 10 tau = 0.5 s, within [20 samples, record / 2].
  EXPECT_NEAR(automatic_segment_duration(modes, 20.0, 1e-3), 0.5, 1e-12);
  EXPECT_NEAR(automatic_segment_duration(modes, 0.6, 1e-3), 0.3, 1e-12);
}

TEST(SystemFitOptions, ConfigurationErrorsNameTheLocation) {
  const std::string text = R"({"model": "system", "options": {"system": "toy_cylinder", "methd": "auto"}})";
  const JsonDocument locator(text, "fit.json");
  const nlohmann::json j = nlohmann::json::parse(text);
  try {
    parse_system_fit_options(j["options"], locator);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("fit.json:1:"));
    EXPECT_THAT(e.what(), HasSubstr("did you mean \"method\""));
  }
  auto error_of = [&](const std::string& options) {
    const std::string t = R"({"model": "system", "options": )" + options + "}";
    const JsonDocument l(t, "fit.json");
    try {
      parse_system_fit_options(nlohmann::json::parse(t)["options"], l);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_of(R"({"system": "boom", "effects": ["coulomb"]})"), HasSubstr("unknown effect \"coulomb\""));
  EXPECT_THAT(error_of(R"({"system": "boom", "method": "shooting"})"), HasSubstr("expected auto, single_shooting"));
  EXPECT_THAT(error_of(R"({"system": "boom", "continuity_tolerance": 0})"), HasSubstr("continuity_tolerance must be > 0"));
  EXPECT_THAT(error_of(R"({"mode": "open_loop"})"), HasSubstr("needs \"system\""));
  const SystemFitOptions ok = parse_system_fit_options(
      nlohmann::json::parse(R"({"system": "toy_cylinder", "effects": {"coulomb_friction": true}, "inputs": {"pS": 1e7},
                                "method": "multiple_shooting", "segment_duration": 0.2, "offsets": ["pA"]})"),
      JsonDocument());
  EXPECT_TRUE(ok.effects.has(Effect::coulomb_friction));
  EXPECT_EQ(ok.method, Method::kMultipleShooting);
  EXPECT_EQ(ok.constant_inputs.at("pS"), 1e7);
  EXPECT_EQ(ok.offsets, std::vector<std::string>{"pA"});
}

TEST(SystemFitSetup, UnknownNamesAndMissingInputsAreInputErrors) {
  static const bool registered = testing::register_toy_cylinder_fit();
  ASSERT_TRUE(registered);
  testing::SyntheticSpec spec;
  spec.label = "short.csv";
  spec.time = testing::uniform_time(0.05, 2000.0);
  spec.inputs["u"] = std::vector<double>(spec.time.size(), 0.0);
  spec.inputs["pS"] = {10e6};  // constant: not recorded
  spec.outputs = {"y"};
  const Experiment e = testing::make_synthetic(ToyCylinder(kEffects), defaults(), spec);
  SystemFitSetup s;
  s.options.system = "toy_cylinder";
  s.estimation = {e};
  fit::ParameterSpec mass;
  mass.name = "load.mas";
  mass.free = true;
  s.parameters = {mass};
  s.signals = {signal_spec("y", 1e-5)};
  EXPECT_THAT([&] { run_system_fit(s); }, ::testing::ThrowsMessage<InputError>(HasSubstr("did you mean \"load.mass\"")));
  mass.name = "load.mass";
  s.parameters = {mass};
  EXPECT_THAT([&] { run_system_fit(s); }, ::testing::ThrowsMessage<InputError>(HasSubstr("lacks input pS")));
  s.options.system = "tyo";
  EXPECT_THAT([&] { run_system_fit(s); }, ::testing::ThrowsMessage<InputError>(HasSubstr("unknown system \"tyo\"")));
}

}  // namespace
}  // namespace hydroid::system_fit
