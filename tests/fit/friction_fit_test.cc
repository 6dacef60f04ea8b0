// Friction from the force balance: recovery of static, Coulomb, viscous friction, Stribeck velocity,
// moving mass and force offset from pressures with noise, quantisation and offset.
//
// Truth path: the piston velocity is an analytic multi-sine v(t) with analytic acceleration a(t); the
// chamber pressures are solved from the exact balance pA·A_A - pB·A_B = m a + F_f(v) + F_0 at the true
// velocity, then corrupted (noise, 1 kPa ADC steps); the fit sees a noisy velocity and acceleration.
// Only the friction map itself is shared with the fit (it is the law under test).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fit_test_support.h"
#include "friction_data.h"
#include "ident/fit/fit_config.h"
#include "ident/fit/fit_engine.h"
#include "models/cylinder/differential_cylinder.h"
#include "models/friction/friction.h"

namespace hydroid::fit {
namespace {

using ::testing::HasSubstr;
using testing::add_signal;
using testing::make_experiment;
using namespace hydroid::fit::testing;

std::string symmetric_config(const std::string& global, const FrictionTruth& start_from, double factor) {
  (void)start_from;
  // The data's friction law smooths sign(v) over 1 mm/s (friction.h's default): the fit uses that law.
  return R"({
  "model": "friction_force_balance", "options": {"regularisation_velocity": 1e-3},
  "experiments": [{"path": "friction_estimation.csv"}],
  "validation": [{"path": "friction_validation.csv"}],
  "free": {
    "friction.static_force": {"start": )" + std::to_string(1200.0 * factor) + R"(, "lower": 0, "upper": 5000},
    "friction.coulomb_force": {"start": )" + std::to_string(800.0 * factor) + R"(, "lower": 0, "upper": 5000},
    "friction.stribeck_velocity": {"start": )" + std::to_string(0.02 * factor) + R"(, "lower": 0.001, "upper": 0.2},
    "friction.viscous_coefficient": {"start": )" + std::to_string(3000.0 * factor) + R"(, "lower": 0, "upper": 20000},
    "load.moving_mass": {"start": )" + std::to_string(150.0 * factor) + R"(, "lower": 0, "upper": 1000},
    "load.force_offset": {"start": )" + std::to_string(400.0 * factor) + R"(, "lower": -3000, "upper": 3000}
  },
  "fixed": {"cylinder.area_A": 7.854e-3, "cylinder.area_B": 5.027e-3},
  "signals": {"friction_force": {"sigma": )" + std::to_string(kForceSigma) + R"(}},
  "global": )" + global + R"(
})";
}

FitJob symmetric_job(const std::string& global, double factor) {
  const FrictionTruth truth;
  const FitConfig config = parse_fit_config(symmetric_config(global, truth, factor), "friction_fit.json");
  std::vector<Experiment> est{friction_experiment("friction_estimation.csv", truth, false, 11, 0.12, 0.4, 0.04, 1.7)};
  std::vector<Experiment> val{friction_experiment("friction_validation.csv", truth, false, 23, 0.08, 0.25, 0.06, 1.1)};
  return prepare_fit(config, std::move(est), std::move(val));
}

std::vector<double> truth_vector(const FitJob& job, const FrictionTruth& t) {
  std::vector<double> theta = job.values();
  theta[job.index("friction.static_force")] = t.Fs;
  theta[job.index("friction.coulomb_force")] = t.Fc;
  theta[job.index("friction.stribeck_velocity")] = t.vs;
  theta[job.index("friction.viscous_coefficient")] = t.b;
  theta[job.index("load.moving_mass")] = t.m;
  theta[job.index("load.force_offset")] = t.F0;
  return theta;
}

TEST(FrictionFit, RecoversSymmetricMapFromNearStart) {
  const FrictionTruth truth;
  const FitJob job = symmetric_job(R"({"method": "none"})", 1.1);
  const FitResult r = run_fit(job);
  testing::print_quality(job, r, "friction_symmetric");
  ASSERT_TRUE(r.success) << r.message;
  // k = 4 sigma: a 4-sigma excursion of one of six parameters happens with probability < 4e-4.
  // Percentages: what 8 s of data at 186 N force noise determine (sigma ~0.2-3 %), with margin.
  testing::expect_recovered(job, r, "friction.static_force", truth.Fs, 4.0, 0.05);
  testing::expect_recovered(job, r, "friction.coulomb_force", truth.Fc, 4.0, 0.03);
  testing::expect_recovered(job, r, "friction.stribeck_velocity", truth.vs, 4.0, 0.15);
  testing::expect_recovered(job, r, "friction.viscous_coefficient", truth.b, 4.0, 0.10);
  testing::expect_recovered(job, r, "load.moving_mass", truth.m, 4.0, 0.10);
  testing::expect_recovered(job, r, "load.force_offset", truth.F0, 4.0, 0.10);
  EXPECT_LE(r.cost, evaluate_cost(job, truth_vector(job, truth)));
  // sigma matches the noise: s^2 = 2 cost/(m - n) within 10 % of 1 (m ~ 4000: sd of s^2 ~ 2 %).
  EXPECT_NEAR(r.residual_variance, 1.0, 0.1);
  ASSERT_EQ(r.validation_quality.size(), 1u);
  // Validation floor: the friction signal spans ~+-1.5 kN against 186 N noise, so the best possible
  // fit % is ~80; 70 % leaves room for the validation set's different velocity content.
  EXPECT_GT(r.validation_quality[0].fit_percent, 70.0);
  EXPECT_TRUE(r.estimation_quality[0].white);
}

TEST(FrictionFit, PoorStartConvergesWithMultistart) {
  const FrictionTruth truth;
  // Every start a factor of 3 off the truth (within the bounds).
  const FitJob job = symmetric_job(R"({"method": "multistart", "starts": 12, "seed": 5})", 3.0);
  const FitResult r = run_fit(job);
  testing::print_quality(job, r, "friction_poor_start");
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.starts.size(), 13u);  // the given start plus 12 Latin-hypercube starts
  testing::expect_recovered(job, r, "friction.static_force", truth.Fs, 4.0, 0.05);
  testing::expect_recovered(job, r, "friction.coulomb_force", truth.Fc, 4.0, 0.03);
  testing::expect_recovered(job, r, "friction.stribeck_velocity", truth.vs, 4.0, 0.15);
  EXPECT_LE(r.cost, evaluate_cost(job, truth_vector(job, truth)));
}

TEST(FrictionFit, PoorStartConvergesWithNlopt) {
  const FrictionTruth truth;
  const FitJob job =
      symmetric_job(R"({"method": "nlopt", "algorithm": "G_MLSL_LDS", "max_evaluations": 3000, "local": "ceres"})", 3.0);
  const FitResult r = run_fit(job);
  testing::print_quality(job, r, "friction_nlopt");
  ASSERT_TRUE(r.success) << r.message;
  testing::expect_recovered(job, r, "friction.static_force", truth.Fs, 4.0, 0.05);
  testing::expect_recovered(job, r, "friction.coulomb_force", truth.Fc, 4.0, 0.03);
  EXPECT_LE(r.cost, evaluate_cost(job, truth_vector(job, truth)));
}

std::string asymmetric_config(bool offset_free) {
  return R"({
  "model": "friction_force_balance", "options": {"variant": "asymmetric", "regularisation_velocity": 1e-3},
  "experiments": [{"path": "asym.csv"}],
  "free": {"friction.static_force_positive": {"start": 1000}, "friction.coulomb_force_positive": {"start": 700},
           "friction.stribeck_velocity_positive": {"start": 0.015}, "friction.viscous_coefficient_positive": {"start": 2500},
           "friction.static_force_negative": {"start": 1300}, "friction.coulomb_force_negative": {"start": 900},
           "friction.stribeck_velocity_negative": {"start": 0.025}, "friction.viscous_coefficient_negative": {"start": 2500})" +
         std::string(offset_free ? R"(, "load.force_offset": {"start": 300}}, "fixed": {"load.moving_mass": 150.0},)"
                                 : R"(}, "fixed": {"load.moving_mass": 150.0, "load.force_offset": 400.0},)") +
         R"(
  "signals": {"friction_force": {"sigma": )" + std::to_string(kForceSigma) + "}}}";
}

TEST(FrictionFit, RecoversAsymmetricMap) {
  const FrictionTruth truth;
  // Offset known (calibrated load cell): extension and retraction levels separate cleanly.
  const FitJob job = prepare_fit(parse_fit_config(asymmetric_config(false), "asym.json"),
                                 {friction_experiment("asym.csv", truth, true, 31, 0.12, 0.4, 0.04, 1.7, 12.0)}, {});
  const FitResult r = run_fit(job);
  testing::print_quality(job, r, "friction_asymmetric");
  ASSERT_TRUE(r.success) << r.message;
  testing::expect_recovered(job, r, "friction.static_force_positive", truth.Fs, 4.0, 0.05);
  testing::expect_recovered(job, r, "friction.coulomb_force_positive", truth.Fc, 4.0, 0.05);
  testing::expect_recovered(job, r, "friction.stribeck_velocity_positive", truth.vs, 4.0, 0.15);
  testing::expect_recovered(job, r, "friction.static_force_negative", truth.Fs_n, 4.0, 0.05);
  testing::expect_recovered(job, r, "friction.coulomb_force_negative", truth.Fc_n, 4.0, 0.05);
  testing::expect_recovered(job, r, "friction.viscous_coefficient_negative", truth.b_n, 4.0, 0.15);
}

TEST(FrictionFit, AsymmetricLevelsWithFreeOffsetAreFlaggedAsCorrelated) {
  // F_0 shifts both branches' levels up while (F_c+ - F_c-)/2 shifts them apart: only the Stribeck
  // shape separates an offset from an asymmetry, so the engine must name the correlated pair.
  const FitJob job = prepare_fit(parse_fit_config(asymmetric_config(true), "asym.json"),
                                 {friction_experiment("asym.csv", FrictionTruth{}, true, 31, 0.12, 0.4, 0.04, 1.7, 12.0)},
                                 {});
  const FitResult r = run_fit(job);
  ASSERT_TRUE(r.success) << r.message;
  bool named = false;
  for (const auto& w : r.warnings) named = named || (w.find("nearly unidentifiable") != std::string::npos &&
                                                     w.find("load.force_offset") != std::string::npos);
  EXPECT_TRUE(named) << "no correlation warning naming force_offset";
}

// ---- configuration errors ------------------------------------------------------------------------

std::string config_with(const std::string& free, const std::string& extra = "") {
  return R"({
  "model": "friction_force_balance",
  "experiments": [{"path": "e.csv"}],
  "free": )" + free + R"(,
  "signals": {"friction_force": {"sigma": 186.0}})" + extra + "\n}";
}

FitJob prepare(const std::string& text, Experiment e) {
  return prepare_fit(parse_fit_config(text, "bad.json"), {std::move(e)}, {});
}

Experiment small_experiment() {
  return friction_experiment("e.csv", FrictionTruth{}, false, 3, 0.1, 0.5, 0.0, 1.0, 2.0);
}

TEST(FrictionFitConfig, UnknownParameterSuggestsNearest) {
  try {
    prepare(config_with(R"({"static_forse": {}})"), small_experiment());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.json:4:28: at /free/static_forse"));
    EXPECT_THAT(e.what(), HasSubstr("/free/static_forse"));
    EXPECT_THAT(e.what(), HasSubstr("did you mean \"friction.static_force\""));
  }
}

TEST(FrictionFitConfig, UnknownSignalSuggestsNearest) {
  const std::string text = R"({"model": "friction_force_balance", "experiments": ["e.csv"],
    "free": {"friction.coulomb_force": {}}, "signals": {"friction_forces": {"sigma": 1}}})";
  try {
    prepare(text, small_experiment());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/signals/friction_forces"));
    EXPECT_THAT(e.what(), HasSubstr("did you mean \"friction_force\""));
  }
}

TEST(FrictionFitConfig, BoundsExcludingStartAreRejected) {
  EXPECT_THROW(
      {
        try {
          parse_fit_config(config_with(R"({"friction.coulomb_force": {"start": 900, "lower": 0, "upper": 500}})"), "bad.json");
        } catch (const InputError& e) {
          EXPECT_THAT(e.what(), HasSubstr("/free/friction.coulomb_force/upper"));
          EXPECT_THAT(e.what(), HasSubstr("bounds exclude the start value"));
          throw;
        }
      },
      InputError);
  // Start from the table default (Fs = 8 kN) outside explicit bounds: caught in prepare_fit.
  try {
    prepare(config_with(R"({"friction.static_force": {"upper": 5000}})"), small_experiment());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/free/friction.static_force"));
    EXPECT_THAT(e.what(), HasSubstr("bounds exclude the start value"));
  }
}

TEST(FrictionFitConfig, ParameterTheDataCannotInformIsRejected) {
  // Actuator force F recorded: the piston areas do not enter the residual.
  Experiment e = small_experiment();
  std::vector<double> force(e.size(), 1000.0);
  add_signal(e, "F", force);
  try {
    prepare(config_with(R"({"friction.coulomb_force": {"start": 800}, "cylinder.area_A": {}})"), std::move(e));
    FAIL() << "no error";
  } catch (const InputError& err) {
    EXPECT_THAT(err.what(), HasSubstr("/free/cylinder.area_A"));
    EXPECT_THAT(err.what(), HasSubstr("the data cannot inform free parameter \"cylinder.area_A\""));
  }
  // Mass free but zero acceleration recorded.
  Experiment still = small_experiment();
  for (auto& s : still.signals)
    if (s.name == "a") std::fill(s.values.begin(), s.values.end(), 0.0);
  try {
    prepare(config_with(R"({"friction.coulomb_force": {"start": 800}, "load.moving_mass": {"start": 10}})"), std::move(still));
    FAIL() << "no error";
  } catch (const InputError& err) {
    EXPECT_THAT(err.what(), HasSubstr("the data cannot inform free parameter \"load.moving_mass\""));
  }
}

TEST(FrictionFitConfig, MissingSignalIsNamed) {
  Experiment e = small_experiment();
  e.signals.erase(e.signals.begin());  // drop v
  try {
    prepare(config_with(R"({"friction.coulomb_force": {"start": 800}})"), std::move(e));
    FAIL() << "no error";
  } catch (const InputError& err) {
    EXPECT_THAT(err.what(), HasSubstr("/experiments/0"));
    EXPECT_THAT(err.what(), HasSubstr("lacks signal v"));
  }
}

TEST(FrictionFitConfig, UnknownKeysAndModelsSuggestNearest) {
  try {
    parse_fit_config(R"({"model": "friction_force_balance", "experiment": []})", "bad.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("did you mean \"experiments\""));
  }
  try {
    prepare(R"({"model": "friction_force_balanse", "experiments": ["e.csv"]})", small_experiment());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.json:1:11: at /model"));
    EXPECT_THAT(e.what(), HasSubstr("did you mean \"friction_force_balance\""));
  }
  try {
    parse_fit_config("{\"model\": \"x\",\n  \"experiments\": [}", "bad.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.json:2:"));
    EXPECT_THAT(e.what(), HasSubstr("not valid JSON"));
  }
}

// ---- options: stribeck, regularisation_velocity, minimum_speed; relative error --------------------

TEST(FrictionFitConfig, StribeckOffRemovesItsParametersWithALocatedError) {
  const std::string text = R"({"model": "friction_force_balance", "options": {"stribeck": false},
    "experiments": ["e.csv"], "free": {"friction.coulomb_force": {"start": 800}, "friction.static_force": {}},
    "signals": {"friction_force": {"sigma": 186.0}}})";
  try {
    prepare(text, small_experiment());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/free/friction.static_force"));
    EXPECT_THAT(e.what(), HasSubstr("belongs to the Stribeck term"));
    EXPECT_THAT(e.what(), HasSubstr("/options/stribeck"));
  }
  try {
    prepare(R"({"model": "friction_force_balance", "options": {"stribeck": "no"}, "experiments": ["e.csv"]})",
            small_experiment());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/options/stribeck"));
    EXPECT_THAT(e.what(), HasSubstr("expected true"));
  }
}

TEST(FrictionFit, StribeckOffFitsCoulombAndViscousFriction) {
  // Truth without a Stribeck drop (Fs = Fc): the reduced map is the exact law, so the fit recovers
  // Fc and b within 4 sigma and reaches a cost no higher than the truth's.
  FrictionTruth truth;
  truth.Fs = truth.Fc;
  const std::string text = R"({"model": "friction_force_balance", "options": {"stribeck": false,
    "regularisation_velocity": 1e-3}, "experiments": ["e.csv"],
    "free": {"friction.coulomb_force": {"start": 500}, "friction.viscous_coefficient": {"start": 1000}, "load.moving_mass": {"start": 100},
             "load.force_offset": {"start": 0, "lower": -3000, "upper": 3000}},
    "fixed": {"cylinder.area_A": 7.854e-3, "cylinder.area_B": 5.027e-3},
    "signals": {"friction_force": {"sigma": )" + std::to_string(kForceSigma) + "}}}";
  const FitJob job =
      prepare(text, friction_experiment("e.csv", truth, false, 11, 0.12, 0.4, 0.04, 1.7));
  EXPECT_EQ(job.index("friction.static_force"), -1);
  EXPECT_EQ(job.index("friction.stribeck_velocity"), -1);
  const FitResult r = run_fit(job);
  ASSERT_TRUE(r.success) << r.message;
  testing::expect_recovered(job, r, "friction.coulomb_force", truth.Fc, 4.0, 0.03);
  testing::expect_recovered(job, r, "friction.viscous_coefficient", truth.b, 4.0, 0.10);
  std::vector<double> at_truth = job.values();
  at_truth[job.index("friction.coulomb_force")] = truth.Fc;
  at_truth[job.index("friction.viscous_coefficient")] = truth.b;
  at_truth[job.index("load.moving_mass")] = truth.m;
  at_truth[job.index("load.force_offset")] = truth.F0;
  EXPECT_LE(r.cost, evaluate_cost(job, at_truth));
}

TEST(FrictionFit, DefaultRegularisationVelocityFollowsTheDataAndAnExplicitValueWins) {
  const Experiment e = small_experiment();
  double top = 0.0;
  for (const double v : e.require("v", "test")) top = std::max(top, std::abs(v));
  const FitJob job = prepare(config_with(R"({"friction.coulomb_force": {"start": 800}})"), e);
  const nlohmann::json options = job.model->resolved_options();
  EXPECT_DOUBLE_EQ(options["regularisation_velocity"].get<double>(), 1e-3 * top);
  EXPECT_EQ(options["regularisation_velocity_source"], "data");
  bool noted = false;
  for (const auto& n : job.notes) noted = noted || n.find("regularisation_velocity = ") != std::string::npos;
  EXPECT_TRUE(noted) << "the summary does not report the chosen width";
  const FitJob given = prepare(config_with(R"({"friction.coulomb_force": {"start": 800}})",
                                           R"(, "options": {"regularisation_velocity": 2e-3})"),
                               e);
  EXPECT_DOUBLE_EQ(given.model->resolved_options()["regularisation_velocity"].get<double>(), 2e-3);
  EXPECT_EQ(given.model->resolved_options()["regularisation_velocity_source"], "configured");
}

TEST(FrictionFit, RelativeErrorIsTheResidualNormOverTheActuatorForceNorm) {
  // Computed here from the raw signals: F_h = pA A_A - pB A_B, residual = F_h - m a - F_0 - F_f(v).
  const Experiment e = small_experiment();
  const FitJob job =
      prepare(config_with(R"({"friction.coulomb_force": {"start": 800}})",
                          R"(, "options": {"stribeck": false, "regularisation_velocity": 1e-3, "minimum_speed": 0.05})"),
              e);
  std::vector<double> theta = job.values();
  const auto& v = e.require("v", "test");
  const auto& a = e.require("a", "test");
  const auto& pa = e.require("pA", "test");
  const auto& pb = e.require("pB", "test");
  const double fc = theta[job.index("friction.coulomb_force")], b = theta[job.index("friction.viscous_coefficient")];
  const double coefficients[4] = {fc, fc, 1.0, b};  // F_s = F_c: no Stribeck drop
  const FrictionParams<double> p = params_from_block(kFrictionFields<double>, coefficients);  // eps = 1e-3
  double error = 0.0, norm = 0.0;
  std::size_t used = 0;
  for (std::size_t k = 0; k < e.size(); ++k) {
    if (std::abs(v[k]) < 0.05) continue;
    const double force = pa[k] * theta[job.index("cylinder.area_A")] - pb[k] * theta[job.index("cylinder.area_B")];
    const double r = force - theta[job.index("load.moving_mass")] * a[k] - theta[job.index("load.force_offset")] - friction_force(v[k], p);
    error += r * r;
    norm += force * force;
    ++used;
  }
  ASSERT_GT(used, 10u);
  ASSERT_LT(used, e.size());
  const auto rows = evaluate_quality(job, {e}, theta);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].samples, used);
  EXPECT_EQ(rows[0].relative_error_reference, "F_h");
  EXPECT_NEAR(rows[0].relative_error, std::sqrt(error / norm), 1e-12);
}

}  // namespace
}  // namespace hydroid::fit
