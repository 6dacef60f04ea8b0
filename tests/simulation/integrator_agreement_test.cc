// The two integrators agree on every registered system and on each kind of experiment it runs:
// fixed-step RK4 at its automatic step (what fits use) against the adaptive Rosenbrock reference
// (relative tolerance 1e-8 on state / scale), on the inputs of the bundled experiments (valve steps,
// stairs, chirps, pink noise, sines) and on closed-loop reference steps.
//
// Tolerance: RK4's global error at the automatic step (|lambda|max h = 2) is dominated by the
// non-smooth parts of the models (spool saturation, the regularised sign of friction, orifice
// square roots near zero pressure drop), where a fixed step cannot place itself on the kink; on the
// smooth parts it is ~(h / T)^4 and negligible. Synthetic inputs are sampled at the rates of the
// bundled data of the same system (boom 1 kHz; table 2 kHz, as the actuator's records: at 1 kHz
// the step rule allows |lambda| h = 0.94 and RK4's phase error on the table's accelerations
// reaches 0.56 % of their range). We require every output within 0.5 % of its range
// over the run (max abs difference), with 0.01 % of the output's peak as a floor for outputs that
// barely move (e.g. a supply pressure): below every sensor noise level of datasets/README.md.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "ident/data/experiment.h"
#include "ident/params/parameter_set.h"
#include "ident/simulation/simulate_experiment.h"

namespace hydroid {
namespace {

struct AgreementCase {
  std::string label;
  std::string model;      ///< registered system
  std::string mode;       ///< "" = default
  std::string dataset;    ///< bundled CSV the inputs come from ("" = synthetic, see make_inputs)
  double duration = 0.0;  ///< [s] simulated prefix of the record
  double rate = 1000.0;   ///< [Hz] sample rate of synthetic inputs (bundled data keep their own)
};

std::ostream& operator<<(std::ostream& os, const AgreementCase& c) { return os << c.label; }

std::string source(const std::string& relative) { return std::string(HYDROID_SOURCE_DIR) + "/" + relative; }

Experiment prefix(const Experiment& e, double duration) {
  Experiment out = e;
  std::size_t n = 0;
  while (n < e.time.size() && e.time[n] <= e.time.front() + duration + 1e-12) ++n;
  out.time.resize(n);
  for (auto& s : out.signals) s.values.resize(std::min(n, s.values.size()));
  return out;
}

// Synthetic inputs for systems without a bundled experiment (table; closed-loop boom).
Experiment make_inputs(const SystemDeclaration& d, const ModeInfo& mode, double duration, double rate) {
  Experiment e;
  e.path = "(synthetic input)";
  const std::size_t n = static_cast<std::size_t>(duration * rate) + 1;
  for (std::size_t i = 0; i < n; ++i) e.time.push_back(static_cast<double>(i) / rate);
  e.uniform_sampling = true;
  e.sample_period = 1.0 / rate;
  (void)d;
  for (const std::string& name : mode.inputs) {
    Signal s;
    s.name = name;
    for (double t : e.time) {
      double value = 0.0;
      if (s.name == "pS") value = 2.0e7;
      else if (s.name == "pT") value = 2.0e5;
      else if (s.name == "theta_ref") value = t < 0.5 ? -50.0 * M_PI / 180.0 : -80.0 * M_PI / 180.0;
      else {  // a valve command: a step and a 5 Hz sine, different per actuator
        const double phase = 0.7 * static_cast<double>(s.name.back());
        value = (t > 0.1 ? 0.05 : 0.0) + 0.05 * std::sin(2.0 * M_PI * 5.0 * t + phase);
      }
      s.values.push_back(value);
    }
    e.signals.push_back(s);
  }
  return e;
}

class IntegratorAgreement : public ::testing::TestWithParam<AgreementCase> {};

TEST_P(IntegratorAgreement, Rk4AtTheAutomaticStepMatchesTheRosenbrockReference) {
  const AgreementCase& c = GetParam();
  const SystemEntry* entry = find_system(c.model);
  ASSERT_NE(entry, nullptr) << c.model;
  // The bundled nominal parameter file (with its effects), else the table defaults (table).
  const std::string nominal = source("datasets/nominal/" + c.model + ".json");
  const ParameterSet set = std::ifstream(nominal).good()
                               ? read_parameter_set(nominal)
                               : make_parameter_set(c.model, entry->declaration().parameters.data(),
                                                    entry->declaration().parameters.size());
  const auto system = system_for(set, c.mode);
  const SystemDeclaration& d = system->declaration();
  const std::vector<double> params = flat_parameters(d, set, true);
  const Experiment input = c.dataset.empty() ? make_inputs(d, system->mode(), c.duration, c.rate)
                                             : prefix(load_experiment(source(c.dataset)), c.duration);

  SimulationOptions fast;
  const SimulationResult rk4 = simulate_experiment(*system, params, input, fast);
  ASSERT_TRUE(rk4.report.status.ok) << rk4.report.status.message;
  SimulationOptions reference;
  reference.integrator = Integrator::rosenbrock;
  const SimulationResult ros = simulate_experiment(*system, params, input, reference);
  ASSERT_TRUE(ros.report.status.ok) << ros.report.status.message;
  ASSERT_EQ(rk4.experiment.signals.size(), ros.experiment.signals.size());

  std::string table = describe(rk4.report) + "\n";
  for (std::size_t j = 0; j < rk4.experiment.signals.size(); ++j) {
    const auto& a = rk4.experiment.signals[j].values;
    const auto& b = ros.experiment.signals[j].values;
    ASSERT_EQ(a.size(), b.size());
    const auto [lo, hi] = std::minmax_element(b.begin(), b.end());
    double worst = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      ASSERT_TRUE(std::isfinite(a[k])) << rk4.experiment.signals[j].name << " at sample " << k;
      worst = std::max(worst, std::abs(a[k] - b[k]));
    }
    const std::string& name = rk4.experiment.signals[j].name;
    const double range = *hi - *lo;
    const double peak = std::max(std::abs(*lo), std::abs(*hi));
    const double floor = 1e-4 * peak + 1e-12;  // 0.01 % of the peak: below any sensor's noise
    const double allowed = std::max(5e-3 * range, floor);
    char line[256];
    std::snprintf(line, sizeof line, "  %-10s max |rk4 - rosenbrock| = %-10.3g range %-10.3g allowed %.3g %s\n",
                  name.c_str(), worst, range, allowed, d.outputs[j].unit.c_str());
    table += line;
    EXPECT_LE(worst, allowed) << name;
  }
  std::cout << c.label << ": " << table;
  RecordProperty("agreement", table);
}

INSTANTIATE_TEST_SUITE_P(
    Systems, IntegratorAgreement,
    ::testing::Values(AgreementCase{"valve_bench_stair", "valve_bench", "", "datasets/valve_data1.csv", 3.0},
                      AgreementCase{"valve_bench_steps", "valve_bench", "", "datasets/valve_data3.csv", 3.0},
                      AgreementCase{"valve_bench_pressure_stair", "valve_bench", "", "datasets/valve_data4.csv", 3.0},
                      AgreementCase{"boom_steps", "boom", "open_loop", "datasets/boom_data4.csv", 4.0},
                      AgreementCase{"boom_chirp_pink", "boom", "open_loop", "datasets/boom_data8.csv", 4.0},
                      AgreementCase{"boom_closed_loop_step", "boom", "closed_loop", "", 2.0},
                      AgreementCase{"actuator_sine", "actuator", "", "datasets/table_sine_20mm.csv", 1.0},
                      AgreementCase{"actuator_pink", "actuator", "", "datasets/table_pink.csv", 1.0},
                      AgreementCase{"actuator_valve_steps", "actuator", "", "datasets/table_valve_step.csv", 0.5},
                      AgreementCase{"table_steps_and_sines", "table", "", "", 0.5, 2000.0}),
    [](const ::testing::TestParamInfo<AgreementCase>& info) { return info.param.label; });

}  // namespace
}  // namespace hydroid
