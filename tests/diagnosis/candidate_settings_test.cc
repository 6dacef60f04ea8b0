// The "diagnose" block of a configuration (ident/diagnosis/candidate_settings.h): values read in
// SI, and every mistake an InputError naming the file, line and the key.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "ident/core/input_error.h"
#include "ident/diagnosis/diagnose.h"
#include "ident/fit/fit_config.h"
#include "models/systems/actuator.h"
#include "models/systems/boom.h"

namespace hydroid::diagnosis {
namespace {

using ::testing::HasSubstr;

CandidateSettings read(const std::string& text, const std::string& system = "actuator") {
  return candidate_settings_from_config(nlohmann::json::parse(text), system, JsonDocument(text, "cfg.json"));
}

std::string error_of(const std::string& text, const std::string& system = "actuator") {
  try {
    read(text, system);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CandidateSettings, ReadsBoundsAndStarts) {
  const CandidateSettings s = read(R"({"diagnose": {"candidates": {
      "slew_rate_limit": {"valve.slew_rate_limit": {"lower": 10, "upper": 2000, "start": 100}},
      "transport_delay": {"valve.delay": {"upper": 0.2}}}}})");
  ASSERT_EQ(s.size(), 2u);
  const ParameterSearch& slew = s.at(Effect::slew_rate_limit).at("valve.slew_rate_limit");
  EXPECT_EQ(*slew.lower, 10.0);
  EXPECT_EQ(*slew.upper, 2000.0);
  EXPECT_EQ(*slew.start, 100.0);
  const ParameterSearch& delay = s.at(Effect::transport_delay).at("valve.delay");
  EXPECT_FALSE(delay.lower);
  EXPECT_EQ(*delay.upper, 0.2);
  EXPECT_FALSE(delay.start);
  EXPECT_TRUE(read(R"({"model": "system"})").empty());
}

TEST(CandidateSettings, MistakesAreLocated) {
  EXPECT_THAT(error_of("{\"diagnose\": {\"candidates\": {\n  \"slew_rate\": {}}}}"),
              HasSubstr("cfg.json:2:16: at /diagnose/candidates/slew_rate: unknown effect \"slew_rate\""));
  EXPECT_THAT(error_of(R"({"diagnose": {"candidates": {"slew_rate_limit": {"valve.slew_rate": {"upper": 1}}}}})"),
              HasSubstr("at /diagnose/candidates/slew_rate_limit/valve.slew_rate: \"valve.slew_rate\" is not a "
                        "parameter of slew_rate_limit (valve.slew_rate_limit); did you mean \"valve.slew_rate_limit\"?"));
  EXPECT_THAT(error_of(R"({"diagnose": {"candidates": {"hose_compliance": {}}}})", "actuator"),
              HasSubstr("system actuator does not support the effect \"hose_compliance\""));
  EXPECT_THAT(error_of(R"({"diagnose": {"candidates": {"transport_delay": {"valve.delay": {"lower": 0.1, "upper": 0.01}}}}})"),
              HasSubstr("at /diagnose/candidates/transport_delay/valve.delay/upper: upper must exceed lower"));
  EXPECT_THAT(error_of(R"({"diagnose": {"candidates": {"transport_delay": {"valve.delay": {"upper": 0.01, "start": 0.02}}}}})"),
              HasSubstr("valve.delay/start: start lies outside the configured bounds"));
  EXPECT_THAT(error_of(R"({"diagnose": {"candidates": {"transport_delay": {"valve.delay": {"upper": "1 ms"}}}}})"),
              HasSubstr("valve.delay/upper: expected a finite number (SI, s)"));
  EXPECT_THAT(error_of(R"({"diagnose": {"candidates": {"transport_delay": {"valve.delay": {"max": 1}}}}})"),
              HasSubstr("valve.delay/max: unknown key \"max\"; known: lower, upper, start"));
  EXPECT_THAT(error_of(R"({"diagnose": {"bounds": {}}})"),
              HasSubstr("at /diagnose/bounds: unknown key \"bounds\" of the diagnose block; known: candidates"));
}

// A whole configuration with the block parses (fit_config.cc knows the key) and keeps it.
TEST(CandidateSettings, ConfigurationAcceptsTheBlock) {
  const std::string text = R"({"model": "system", "options": {"system": "boom"}, "experiments": ["a.csv"],
      "diagnose": {"candidates": {"hose_compliance": {"hose_A.bulk_modulus": {"lower": 1e8, "upper": 2e9}}}}})";
  const fit::FitConfig config = fit::parse_fit_config(text, "cfg.json");
  const CandidateSettings s = candidate_settings_from_config(config.json, "boom", config.locator);
  EXPECT_EQ(*s.at(Effect::hose_compliance).at("hose_A.bulk_modulus").lower, 1e8);
}

}  // namespace
}  // namespace hydroid::diagnosis
