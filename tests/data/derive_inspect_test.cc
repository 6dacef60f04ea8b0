// A CSV with a sidecar that derives F, v and a, through `hydroid inspect` (text and --json): the
// derived signals are listed like recorded ones, with how they were made and the samples dropped.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/data/temp_files.h"
#include "tests/support/command_line.h"

namespace hydroid {
namespace {

using ::testing::HasSubstr;
using test_support::CommandRun;
using test_support::run_hydroid;
using testing_data::write_temp;

constexpr double pi = 3.14159265358979323846;

/// 1 kHz, 1 s: y = 0.02 sin(2 pi 3 t) m, vir = 2 V + 1 V sin(2 pi 3 t), u a held command.
std::string write_bench() {
  std::string csv = "t,y,vir,u\n";
  char line[120];
  for (int i = 0; i <= 1000; ++i) {
    const double t = i / 1000.0;
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%d\n", t, 0.02 * std::sin(2 * pi * 3 * t),
                  2.0 + std::sin(2 * pi * 3 * t), i < 500 ? 0 : 1);
    csv += line;
  }
  write_temp("inspect_bench.json", R"({"description": "derive round trip", "units": {"vir": "V"},
    "noise": {"y": 1e-5, "vir": 0.001},
    "derive": [
      {"name": "F", "gain": {"of": "vir", "factor": 35.15, "offset": 0.0}, "unit": "N"},
      {"name": "v", "derivative": {"of": "y", "order": 1},
                    "filter": {"type": "butterworth", "order": 4, "cutoff": 30.0}},
      {"name": "a", "derivative": {"of": "y", "order": 2},
                    "filter": {"type": "savitzky_golay", "window": 31, "order": 3}}]})");
  return write_temp("inspect_bench.csv", csv);
}

TEST(DeriveInspect, TextListsDerivedSignalsWithTheirDerivationAndDroppedSamples) {
  const CommandRun r = run_hydroid("inspect " + write_bench());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("processing:  derived signals: every signal trimmed"));
  EXPECT_THAT(r.output, HasSubstr("samples at the start,"));
  EXPECT_THAT(r.output, HasSubstr("(derived)"));
  EXPECT_THAT(r.output, HasSubstr("derived signals:"));
  EXPECT_THAT(r.output, HasSubstr("gain: 35.15 N per V of vir (sidecar); noise std 0.03515 N"));
  EXPECT_THAT(r.output, HasSubstr("derivative order 1 of y, Butterworth order 4"));
  EXPECT_THAT(r.output, HasSubstr("Savitzky-Golay window 31 order 3"));
  EXPECT_THAT(r.output, HasSubstr("zero_order"));  // u
}

TEST(DeriveInspect, JsonCarriesDerivationHoldAndProcessing) {
  const CommandRun r = run_hydroid("inspect --json " + write_bench() + " 2>/dev/null");
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["processing"].size(), 1u);
  const std::size_t start = j["processing"][0]["dropped_start"];
  EXPECT_EQ(j["samples"].get<std::size_t>(), 1001u - 2 * start);
  bool saw_v = false;
  for (const auto& s : j["signals"]) {
    if (s["name"] == "u") {
      EXPECT_EQ(s["hold"], "zero_order");
    }
    if (s["name"] == "y") {
      EXPECT_EQ(s["derived"], false);
    }
    if (s["name"] != "v") continue;
    saw_v = true;
    EXPECT_EQ(s["derived"], true);
    EXPECT_EQ(s["si_unit"], "m/s");
    EXPECT_EQ(s["hold"], "linear");
    // v = 0.02 * 6 pi cos(6 pi t): max 0.377 m/s (sampled at 1 kHz, the peak is within 1e-4).
    EXPECT_NEAR(s["max"].get<double>(), 0.02 * 6 * pi, 1e-4 * 0.02 * 6 * pi);
    EXPECT_THAT(s["derivation"].get<std::string>(), HasSubstr("samples lost at the ends"));
  }
  EXPECT_TRUE(saw_v);
}

}  // namespace
}  // namespace hydroid
