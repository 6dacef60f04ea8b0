// datasets/examples/contract_example.csv is made by the formulas below (and stated in its sidecar
// contract_example.json): a data-contract example in non-SI units, NOT a measurement.
// This test regenerates the file text and requires the bundled file to be byte-identical, then
// loads it and checks the SI values against the formulas.
// To rewrite the bundled file after changing the formulas:
//   HYDROID_WRITE_EXAMPLE=1 build-data/tests/data_contract_example_test

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "ident/data/experiment.h"
#include "ident/data/summary.h"

namespace hydroid {
namespace {

const std::string example_csv = std::string(HYDROID_SOURCE_DIR) + "/datasets/examples/contract_example.csv";

constexpr double pi = 3.14159265358979323846;
constexpr double omega = 2.0 * pi * 1.0;  // 1 Hz [rad/s]
constexpr int rows = 401;                 // 2 s at 200 Hz
constexpr double step = 0.005;            // [s]
constexpr double area_A = 2e-3;           // piston area on side A [m^2] (qA = area_A * v)

struct Row {
  double t, u, spool_pct, p_supply_bar, p_chamber_1_bar, p_chamber_2_bar, y_mm, v_mm_s, qA_l_min, theta_deg;
};

Row formula(int i) {
  Row r{};
  r.t = i * step;
  r.u = std::clamp(1.25 * std::sin(omega * r.t), -1.0, 1.0);
  r.spool_pct = 90.0 * std::sin(omega * r.t - 0.2);
  r.p_supply_bar = 200.0;
  r.p_chamber_1_bar = 100.0 + 40.0 * std::sin(omega * r.t);
  r.p_chamber_2_bar = 100.0 - 40.0 * std::sin(omega * r.t);
  r.y_mm = 40.0 * std::sin(omega * r.t - 0.5);
  r.v_mm_s = 40.0 * omega * std::cos(omega * r.t - 0.5);
  r.qA_l_min = area_A * (r.v_mm_s * 1e-3) * 60000.0;
  r.theta_deg = 30.0 * std::sin(omega * r.t - 0.5);
  return r;
}

std::string generate() {
  std::ostringstream out;
  out << "# hydroid data-contract example: values made by formulas (see contract_example.json), NOT a measurement.\n"
         "# Non-SI units on purpose (bar, %, mm, mm/s, l/min, deg); the sidecar converts them and maps columns.\n"
         "# Regenerate: HYDROID_WRITE_EXAMPLE=1 build/tests/data_contract_example_test\n"
         "t,u,spool,p_supply,p_chamber_1,p_chamber_2,y,v,qA,theta\n";
  char line[256];
  for (int i = 0; i < rows; ++i) {
    const Row r = formula(i);
    std::snprintf(line, sizeof line, "%.3f,%.6f,%.4f,%.1f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", r.t, r.u, r.spool_pct,
                  r.p_supply_bar, r.p_chamber_1_bar, r.p_chamber_2_bar, r.y_mm, r.v_mm_s, r.qA_l_min, r.theta_deg);
    out << line;
  }
  return out.str();
}

TEST(ContractExample, BundledFileIsWhatTheFormulasGive) {
  const std::string text = generate();
  if (std::getenv("HYDROID_WRITE_EXAMPLE") != nullptr) {
    std::ofstream(example_csv, std::ios::binary) << text;
  }
  std::ifstream in(example_csv, std::ios::binary);
  ASSERT_TRUE(in) << example_csv;
  std::ostringstream bundled;
  bundled << in.rdbuf();
  EXPECT_EQ(bundled.str(), text) << "datasets/examples/contract_example.csv differs from its formulas";
}

TEST(ContractExample, LoadsInSiWithMappedColumns) {
  const Experiment e = load_experiment(example_csv);
  ASSERT_EQ(e.size(), static_cast<std::size_t>(rows));
  EXPECT_TRUE(e.uniform_sampling);
  EXPECT_NEAR(e.sample_period, step, 1e-15);
  EXPECT_THAT(e.description, ::testing::HasSubstr("NOT a measurement"));
  // Tolerance: half a unit of the last printed decimal (1e-4 in file units for %.4f columns,
  // 1e-6 for u), times the unit factor, plus double rounding.
  for (int i = 0; i < rows; i += 7) {
    const Row r = formula(i);
    EXPECT_NEAR(e.require("u", "test")[i], r.u, 0.5e-6 + 1e-15);
    EXPECT_NEAR(e.require("x", "test")[i], r.spool_pct / 100.0, 0.5e-6 + 1e-15);
    EXPECT_NEAR(e.require("pS", "test")[i], 200e5, 1e-6);
    EXPECT_NEAR(e.require("pA", "test")[i], r.p_chamber_1_bar * 1e5, 0.5e-4 * 1e5 + 1e-6);
    EXPECT_NEAR(e.require("pB", "test")[i], r.p_chamber_2_bar * 1e5, 0.5e-4 * 1e5 + 1e-6);
    EXPECT_NEAR(e.require("y", "test")[i], r.y_mm * 1e-3, 0.5e-7 + 1e-15);
    EXPECT_NEAR(e.require("v", "test")[i], r.v_mm_s * 1e-3, 0.5e-7 + 1e-15);
    EXPECT_NEAR(e.require("qA", "test")[i], area_A * r.v_mm_s * 1e-3, 0.5e-4 / 60000.0 + 1e-15);
    EXPECT_NEAR(e.require("theta", "test")[i], r.theta_deg * pi / 180.0, 0.5e-4 * pi / 180.0 + 1e-15);
  }
  EXPECT_EQ(e.find("x")->source_column, "spool");
  EXPECT_EQ(e.find("pA")->source_column, "p_chamber_1");

  // What `hydroid inspect` will report: u clipped at both ends, pS constant, no gaps.
  const ExperimentSummary s = summarize(e);
  EXPECT_TRUE(s.gaps.empty());
  EXPECT_EQ(s.signals[0].name, "u");
  ASSERT_EQ(s.signals[0].clipping.size(), 2u);
  // 1.25 sin(wt) >= 1 for a fraction (pi - 2 asin(0.8)) / (2 pi) = 0.2048 of each period; on the
  // 200 Hz grid over 2 periods that is 2 x 41 samples per side (counted from the formula, +-2).
  EXPECT_NEAR(static_cast<double>(s.signals[0].clipping[1].samples), 82.0, 2.0);
  const auto pS = std::find_if(s.signals.begin(), s.signals.end(), [](const SignalSummary& x) { return x.name == "pS"; });
  ASSERT_NE(pS, s.signals.end());
  EXPECT_TRUE(pS->constant);
}

}  // namespace
}  // namespace hydroid
