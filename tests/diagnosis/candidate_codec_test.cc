// A candidate refit's outcome through encode_candidate / decode_candidate (the bytes MPI ranks
// exchange, ident/diagnosis/candidate_codec.h): every field comes back, each double to the bit
// (0.1 and 1/3 need binary64, 1.5 fits binary32, -0.0, the smallest subnormal, +-inf, NaN), an
// empty optional stays empty, and bytes from elsewhere are refused.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "ident/diagnosis/candidate_codec.h"

namespace hydroid::diagnosis {
namespace {

using ::testing::HasSubstr;

std::uint64_t bits(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

/// Doubles a text or binary32 encoding would change: 0.1 and 1/3 (binary64 only), 1.5 (binary32
/// exact), -0.0, the smallest subnormal, the largest double, +-inf.
const std::vector<double> kAwkward = {0.1,
                                      1.0 / 3.0,
                                      1.5,
                                      -0.0,
                                      std::numeric_limits<double>::denorm_min(),
                                      std::numeric_limits<double>::max(),
                                      std::numeric_limits<double>::infinity(),
                                      -std::numeric_limits<double>::infinity()};

CandidateOutcome sample() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CandidateOutcome o;
  CandidateResult& c = o.result;
  c.effect = Effect::stribeck_friction;
  c.diagnostic_score = 1.0 / 7.0;
  ModelEvaluation& m = c.model;
  m.effects = EffectSet{Effect::coulomb_friction, Effect::stribeck_friction};
  m.success = true;
  m.message = "converged";
  m.free = {"friction.coulomb_force", "friction.stribeck_force"};
  m.estimate = kAwkward;
  m.names = {"a", "b", "c", "d", "e", "f", "g", "h"};
  m.standard_error = {std::nullopt, 2.0 / 3.0};
  m.chi2 = 12345.678901234567;
  m.residuals = 1800;
  m.parameters = 4;
  m.bic = m.chi2 + 4 * std::log(1800.0);
  m.validation_mean_square = 1.0000000000000002;
  m.validation = {{"v.csv", "pA", "Pa", 0.01, nan, 0.002, 1.2, true}};
  m.predictions = {{"v.csv", "pA", "Pa", {0.0, 0.002}, {1e5, 1.1e5}, {nan, 1.05e5}}};
  m.seconds = 3.25;
  m.fit_cost = "12 it, single shooting";
  m.warnings = {"|corr| > 0.95"};
  ParameterSet set;
  set.model = "actuator";
  set.parameters = {{"friction.coulomb_force", 0.1, "N", true, 0.3, 0.0, 5000.0, "Coulomb force", {}},
                    {"valve.delay", 1e-3, "s", false, std::nullopt, std::nullopt, std::nullopt, "", {}}};
  set.effects = {{"coulomb_friction", true}};
  set.structure = {{"opening_interpolation", "linear"}};
  set.hydroid_version = "0.1.0";
  set.created = "2026-12-17T17:00:00Z";
  set.datasets = {{"e.csv", std::string(64, 'a')}};
  set.fit_configuration = {{"model", "system"}};
  set.fit_quality = {{"rmse", 0.1}};
  set.correlation = {{"names", {"a"}}, {"matrix", {{1.0}}}};
  set.source_path = "";
  m.parameter_set = set;
  c.parameters = {{"friction.stribeck_force", "N", 100.0, 1.0 / 3.0, std::nullopt, true},
                  {"friction.stribeck_velocity", "m/s", 0.01, -0.0, 0.1, false}};
  c.delta_bic = -42.5;
  c.added_parameters = 2;
  c.lr_statistic = 60.1;
  c.lr_p_value = 1e-300;
  c.f_statistic = 30.05;
  c.f_p_value = std::numeric_limits<double>::denorm_min();
  c.validation_gain = 0.7;
  c.gap_closed = 0.9;
  c.significant = true;
  c.reason = "dBIC -42.5";
  c.compensating = false;
  c.first_delta_bic = 1e8;
  c.fit_stage = "coarse stage on the leading 2 s";
  c.restarts = {{"multistart 1/3", {{"friction.stribeck_force", 50.0}}, true, -40.0}};
  DiagnosticData d;
  d.experiment = "v.csv";
  d.time = {0.0, 0.002};
  d.residual = {{"pA", {nan, -0.0}}};
  d.sigma = {{"pA", 3000.0}};
  d.simulated = {{"x", {0.1, 0.2}}};
  d.command = {0.01, 0.02};
  d.units = {{"pA", "Pa"}};
  o.diagnostics = {d, d};
  o.progress_line = "  round 1: stribeck_friction (3.2 s)";
  return o;
}

TEST(CandidateCodec, EveryFieldComesBackEveryDoubleToTheBit) {
  const CandidateOutcome sent = sample();
  const std::string bytes = encode_candidate(sent);
  const CandidateOutcome got = decode_candidate(bytes);
  // Encoding what came back gives the same bytes: nothing encoded is lost on the way back.
  EXPECT_EQ(encode_candidate(got), bytes);

  ASSERT_EQ(got.result.model.estimate.size(), kAwkward.size());
  for (std::size_t i = 0; i < kAwkward.size(); ++i)
    EXPECT_EQ(bits(got.result.model.estimate[i]), bits(kAwkward[i])) << "estimate " << i << " = " << kAwkward[i];
  const CandidateResult& c = got.result;
  EXPECT_EQ(c.effect, Effect::stribeck_friction);
  EXPECT_EQ(bits(c.diagnostic_score), bits(1.0 / 7.0));
  EXPECT_TRUE(c.model.effects == (EffectSet{Effect::coulomb_friction, Effect::stribeck_friction}));
  EXPECT_EQ(c.model.free, sent.result.model.free);
  ASSERT_EQ(c.model.standard_error.size(), 2u);
  EXPECT_FALSE(c.model.standard_error[0].has_value());
  EXPECT_EQ(bits(*c.model.standard_error[1]), bits(2.0 / 3.0));
  EXPECT_EQ(bits(c.model.chi2), bits(sent.result.model.chi2));
  EXPECT_EQ(bits(c.model.validation_mean_square), bits(1.0000000000000002));
  EXPECT_TRUE(std::isnan(c.model.validation[0].fit_percent));
  EXPECT_TRUE(c.model.validation[0].without_variance);
  EXPECT_TRUE(std::isnan(c.model.predictions[0].predicted[0]));
  EXPECT_EQ(c.model.predictions[0].predicted[1], 1.05e5);
  ASSERT_TRUE(c.model.parameter_set.has_value());
  const ParameterSet& set = *c.model.parameter_set;
  ASSERT_EQ(set.parameters.size(), 2u);
  EXPECT_EQ(bits(set.parameters[0].value), bits(0.1));
  EXPECT_EQ(set.parameters[0].upper, 5000.0);
  EXPECT_FALSE(set.parameters[1].standard_error.has_value());
  EXPECT_FALSE(set.parameters[1].lower.has_value());
  EXPECT_EQ(set.structure.at("opening_interpolation"), "linear");
  EXPECT_EQ(set.datasets[0].sha256, std::string(64, 'a'));
  EXPECT_EQ(set.correlation, sent.result.model.parameter_set->correlation);
  ASSERT_EQ(c.parameters.size(), 2u);
  EXPECT_FALSE(c.parameters[0].standard_error.has_value());
  EXPECT_EQ(bits(c.parameters[1].value), bits(-0.0));
  EXPECT_TRUE(c.parameters[0].vanishes_at_zero);
  EXPECT_EQ(bits(c.lr_p_value), bits(1e-300));
  EXPECT_EQ(bits(c.f_p_value), bits(std::numeric_limits<double>::denorm_min()));
  EXPECT_TRUE(c.significant);
  EXPECT_EQ(c.first_delta_bic, 1e8);
  ASSERT_EQ(c.restarts.size(), 1u);
  EXPECT_EQ(c.restarts[0].starts.at("friction.stribeck_force"), 50.0);
  ASSERT_EQ(got.diagnostics.size(), 2u);
  EXPECT_TRUE(std::isnan(got.diagnostics[1].residual.at("pA")[0]));
  EXPECT_EQ(bits(got.diagnostics[1].residual.at("pA")[1]), bits(-0.0));
  EXPECT_EQ(got.diagnostics[0].command, sent.diagnostics[0].command);
  EXPECT_EQ(got.progress_line, sent.progress_line);
}

TEST(CandidateCodec, AModelWithoutParameterFileStaysWithout) {
  CandidateOutcome sent = sample();
  sent.result.model.parameter_set.reset();
  EXPECT_FALSE(decode_candidate(encode_candidate(sent)).result.model.parameter_set.has_value());
}

TEST(CandidateCodec, ForeignBytesAreRefused) {
  try {
    decode_candidate("not cbor at all");
    FAIL() << "decoded";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("does not decode"));
  }
}

}  // namespace
}  // namespace hydroid::diagnosis
