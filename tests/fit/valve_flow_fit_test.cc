// Nominal flows of the 4/3 valve and a monotone relative-opening table, recovered from flow data.
//
// Truth path: flows from the EXACT turbulent orifice law Q = Qn o sgn(dp) sqrt(|dp|/dpn) (no
// laminar regularisation, which the fit's directional_valve_flows uses; it differs by < 1e-4
// relative above 5 bar), openings from the report's tables (x = +-1, as in the report's data 4
// and 5) or from a known smooth opening curve; flow-meter noise 2e-6 m^3/s (0.12 l/min) and
// 1e-7 m^3/s quantisation, pressure noise 10 kPa.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fit_test_support.h"
#include "ident/fit/fit_config.h"
#include "ident/fit/fit_engine.h"
#include "models/valve/directional_valve.h"

namespace hydroid::fit {
namespace {

using ::testing::HasSubstr;
using testing::add_signal;
using testing::make_experiment;

constexpr double kDpn = 5e5;
constexpr double kFlowSigma = 2e-6;

double exact_path_flow(double qn, double opening, double dp) {
  return qn * opening * (dp >= 0 ? 1.0 : -1.0) * std::sqrt(std::abs(dp) / kDpn);
}

struct ValveTruth {
  double PA = 5.0e-4, PB = 4.2e-4, AT = 6.1e-4, BT = 3.6e-4;  // m^3/s at 0.5 MPa (30, 25, 37, 22 l/min)
};

/// Report data 4 (x = +1) or data 5 (x = -1): supply pressure ramp with varying chamber pressures.
Experiment valve_experiment(const std::string& label, const ValveTruth& v, double x, unsigned seed) {
  const std::vector<double> t = testing::uniform_time(10.0, 0.01);
  testing::Sensor qa_s(seed, kFlowSigma, 1e-7), qb_s(seed + 1, kFlowSigma, 1e-7);
  testing::Sensor ps_s(seed + 2, 1e4), pa_s(seed + 3, 1e4), pb_s(seed + 4, 1e4);
  const DirectionalValveTables& tables = report_opening_tables();
  const double oPA = tables.PA(x), oPB = tables.PB(x), oAT = tables.AT(x), oBT = tables.BT(x);
  std::vector<double> qA, qB, pS, pA, pB;
  for (const double tk : t) {
    const double ps = 1e6 + 1.9e7 * tk / 10.0;
    const double pa = 0.5 * ps + 0.3 * ps * std::sin(1.3 * tk);
    const double pb = 0.4 * ps + 0.3 * ps * std::sin(0.9 * tk + 1.0);
    qA.push_back(qa_s(exact_path_flow(v.PA, oPA, ps - pa) - exact_path_flow(v.AT, oAT, pa)));
    qB.push_back(qb_s(exact_path_flow(v.PB, oPB, ps - pb) - exact_path_flow(v.BT, oBT, pb)));
    pS.push_back(ps_s(ps));
    pA.push_back(pa_s(pa));
    pB.push_back(pb_s(pb));
  }
  Experiment e = make_experiment(label, t);
  add_signal(e, "qA", qA);
  add_signal(e, "qB", qB);
  add_signal(e, "pS", pS);
  add_signal(e, "pA", pA);
  add_signal(e, "pB", pB);
  add_signal(e, "x", std::vector<double>(t.size(), x));
  return e;
}

TEST(NominalFlowFit, RecoversAllFourPathsFromDataFourAndFive) {
  const ValveTruth truth;
  const std::string text = R"({
  "model": "nominal_flow",
  "experiments": ["data4.csv", "data5.csv"],
  "free": {"valve.nominal_flow_PA": {"start": 3e-4}, "valve.nominal_flow_PB": {"start": 3e-4},
           "valve.nominal_flow_AT": {"start": 3e-4}, "valve.nominal_flow_BT": {"start": 3e-4}},
  "signals": {"qA": {"sigma": 2e-6}, "qB": {"sigma": 2e-6}}
})";
  const FitJob job = prepare_fit(parse_fit_config(text, "nominal.json"),
                                 {valve_experiment("data4.csv", truth, 1.0, 1), valve_experiment("data5.csv", truth, -1.0, 7)},
                                 {});
  const FitResult r = run_fit(job);
  testing::print_quality(job, r, "nominal_flow");
  ASSERT_TRUE(r.success) << r.message;
  // sigma ~ 2e-6 / sqrt(1000 samples) / (sqrt(dp/dpn) ~ 3) ~ 2e-8 m^3/s (0.005 %): 4 sigma and 0.5 %
  // (the pressure noise of 10 kPa enters through sqrt(dp): < 0.1 % at the 2-20 MPa drops used).
  testing::expect_recovered(job, r, "valve.nominal_flow_PA", truth.PA, 4.0, 0.005);
  testing::expect_recovered(job, r, "valve.nominal_flow_PB", truth.PB, 4.0, 0.005);
  testing::expect_recovered(job, r, "valve.nominal_flow_AT", truth.AT, 4.0, 0.005);
  testing::expect_recovered(job, r, "valve.nominal_flow_BT", truth.BT, 4.0, 0.005);
  std::vector<double> theta = job.values();
  theta[job.index("valve.nominal_flow_PA")] = truth.PA;
  theta[job.index("valve.nominal_flow_PB")] = truth.PB;
  theta[job.index("valve.nominal_flow_AT")] = truth.AT;
  theta[job.index("valve.nominal_flow_BT")] = truth.BT;
  EXPECT_LE(r.cost, evaluate_cost(job, theta));
  for (const auto& q : r.estimation_quality) EXPECT_GT(q.fit_percent, 95.0) << q.experiment << " " << q.signal;
}

TEST(NominalFlowFit, PathTheDataDoNotOpenIsOnlyWeaklyInformed) {
  // Data 4 alone (x = +1): P->B and A->T are closed (null leakage 6e-4 and 1e-3 of the opening), so
  // their nominal flows are determined ~1000 times worse than P->A; the relative standard error says so.
  const std::string text = R"({"model": "nominal_flow", "experiments": ["data4.csv"],
    "free": {"valve.nominal_flow_PA": {"start": 3e-4}, "valve.nominal_flow_PB": {"start": 3e-4}},
    "signals": {"qA": {"sigma": 2e-6}, "qB": {"sigma": 2e-6}}})";
  const FitJob job = prepare_fit(parse_fit_config(text, "n.json"), {valve_experiment("data4.csv", ValveTruth{}, 1.0, 3)}, {});
  const FitResult r = run_fit(job);
  ASSERT_TRUE(r.success);
  ASSERT_EQ(r.free_names[0], "valve.nominal_flow_PA");
  const double rel_pa = *r.standard_error[0] / r.estimate[job.index("valve.nominal_flow_PA")];
  const double rel_pb = *r.standard_error[1] / r.estimate[job.index("valve.nominal_flow_PB")];
  EXPECT_LT(rel_pa, 1e-3);
  EXPECT_GT(rel_pb, 100.0 * rel_pa);
}

// ---- opening table ---------------------------------------------------------------------------

/// Known smooth rising opening curve of path P->A (leakage floor, then a smooth rise to 1).
double true_opening(double x) {
  const double s = std::clamp((x - 0.05) / 0.95, 0.0, 1.0);
  return 6e-4 + (1.0 - 6e-4) * s * s * (1.5 - 0.5 * s);
}

Experiment opening_experiment(const std::string& label, unsigned seed, double qn) {
  const std::vector<double> t = testing::uniform_time(20.0, 0.01);
  testing::Sensor q_s(seed, kFlowSigma, 1e-7), p_s(seed + 1, 1e4), x_s(seed + 2, 1e-3);
  std::vector<double> qA, pS, pA, x;
  for (const double tk : t) {
    const double xk = -1.0 + 2.0 * tk / 20.0;  // slow spool sweep, pressure drop held near 5 bar
    const double ps = 1.0e7, pa = ps - 5e5 - 1e5 * std::sin(2.0 * tk);
    qA.push_back(q_s(exact_path_flow(qn, true_opening(xk), ps - pa)));
    pS.push_back(p_s(ps));
    pA.push_back(p_s(pa));
    x.push_back(x_s(xk));
  }
  Experiment e = make_experiment(label, t);
  add_signal(e, "qA", qA);
  add_signal(e, "pS", pS);
  add_signal(e, "pA", pA);
  add_signal(e, "x", x);
  return e;
}

TEST(OpeningTableFit, MonotoneTableFromFlowAgainstSpoolPosition) {
  const double qn = 5.0e-4;
  const std::string text = R"({"model": "opening_table",
    "options": {"path": "PA", "breakpoints": [-1, 0, 0.1, 0.2, 0.35, 0.5, 0.65, 0.8, 1]},
    "experiments": ["sweep.csv"], "validation": ["sweep2.csv"],
    "fixed": {"valve.nominal_flow_PA": 5.0e-4},
    "signals": {"path_flow": {"sigma": 2e-6}},
    "global": {"method": "none"}})";
  const FitJob job = prepare_fit(parse_fit_config(text, "open.json"), {opening_experiment("sweep.csv", 4, qn)},
                                 {opening_experiment("sweep2.csv", 9, qn)});
  const FitResult r = run_fit(job);
  testing::print_quality(job, r, "opening_table");
  ASSERT_TRUE(r.success) << r.message;
  const ParameterSet set = to_parameter_set(job, r);
  const std::vector<double> breakpoints{-1, 0, 0.1, 0.2, 0.35, 0.5, 0.65, 0.8, 1};
  double previous = -1.0;
  for (std::size_t k = 0; k < breakpoints.size(); ++k) {
    const double o = set.value("opening_PA.opening_" + std::to_string(k));
    EXPECT_GE(o, previous) << "not monotone at " << k;  // by construction
    previous = o;
    // Linear interpolation of a curved opening between breakpoints 0.15 apart: the secant error
    // of s^2(1.5 - 0.5 s) is < 0.01 of full opening; flow noise adds < 1e-3.
    EXPECT_NEAR(o, true_opening(breakpoints[k]), 0.012) << "breakpoint " << k;
  }
  ASSERT_EQ(r.validation_quality.size(), 1u);
  EXPECT_GT(r.validation_quality[0].fit_percent, 97.0);
}

TEST(OpeningTableFit, NominalFlowAndTableScaleTogetherAreRankDeficient) {
  const std::string text = R"({"model": "opening_table", "options": {"path": "PA", "breakpoints": [-1, 0, 0.5, 1]},
    "experiments": ["sweep.csv"], "free": {"valve.nominal_flow_PA": {"start": 4e-4}},
    "signals": {"path_flow": {"sigma": 2e-6}}})";
  const FitJob job = prepare_fit(parse_fit_config(text, "open.json"), {opening_experiment("sweep.csv", 4, 5e-4)}, {});
  const FitResult r = run_fit(job);
  ASSERT_TRUE(r.success);
  bool named = false;
  for (const auto& w : r.warnings)
    named = named || (w.find("rank-deficient") != std::string::npos && w.find("valve.nominal_flow_PA") != std::string::npos) ||
            (w.find("nearly unidentifiable") != std::string::npos && w.find("valve.nominal_flow_PA") != std::string::npos);
  EXPECT_TRUE(named) << "Qn and a common shift of all log-increments are one direction; expected a warning";
}

TEST(OpeningTableFit, BadOptionsAreLocated) {
  try {
    prepare_fit(parse_fit_config(R"({"model": "opening_table", "options": {"path": "PX"}, "experiments": ["a.csv"]})",
                                 "o.json"),
                {}, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/options/path"));
    EXPECT_THAT(e.what(), HasSubstr("expected PA, PB, AT or BT"));
  }
}

}  // namespace
}  // namespace hydroid::fit

namespace hydroid::fit {
namespace {

TEST(NominalFlowFit, SigmaDefaultsToTheNoiseStatedInTheDataSidecar) {
  Experiment e = valve_experiment("data4.csv", ValveTruth{}, 1.0, 1);
  for (auto& s : e.signals)
    if (s.name == "qA") s.noise_std = 2e-6;  // as a sidecar "noise": {"qA": ...} would set it
  const std::string text = R"({"model": "nominal_flow", "experiments": ["data4.csv"],
    "free": {"valve.nominal_flow_PA": {"start": 3e-4}}, "signals": {"qA": {}, "qB": {"sigma": 5e-6}}})";
  const FitJob job = prepare_fit(parse_fit_config(text, "n.json"), {e}, {});
  ASSERT_EQ(job.signals.size(), 2u);
  EXPECT_DOUBLE_EQ(job.signals[0].sigma, 2e-6);  // from the data
  EXPECT_DOUBLE_EQ(job.signals[1].sigma, 5e-6);  // the configuration wins
}

}  // namespace
}  // namespace hydroid::fit
