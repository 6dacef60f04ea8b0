// `mpirun -n 2` and `-n 3 hydroid diagnose` (oversubscribed on a small machine; --allow-run-as-root
// for CI) against the single-process run on a generated actuator case with two hidden effects
// (Coulomb friction, cylinder leakage; two rounds, multiple shooting): the diagnosis JSON is the
// single-process one to the last digit but the fields that time the run (wall_seconds, each
// candidate's fit_seconds), and so is the extended parameter file (but "created" and the system
// fit's timings). Under -n 3 the effect accepted in round 1 is refitted on rank 1, so its model,
// statistics and residual data (which round 2's diagnostics read) come from another rank. Multiple
// shooting, because its standard errors once depended on the heap layout, which MPI_Init changes
// (ident/system_fit/system_fitter.h). Skipped in a build without MPI.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/batch/batch_test_files.h"
#include "tests/support/command_line.h"

namespace hydroid {
namespace {

namespace fs = std::filesystem;
using batch_test::read;
using batch_test::without_timings;
using batch_test::write;

/// An actuator record with Coulomb friction (1500 N) and cylinder leakage (4e-11 m^3/(s Pa)): 1 s
/// at 300 Hz of two sines (frequencies f1, f2 [Hz]), noise seed `seed`.
std::string spec(const std::string& name, double f1, double f2, int seed) {
  const nlohmann::json sine1 = {{"type", "sine"}, {"amplitude", 0.03}, {"frequency", f1}};
  const nlohmann::json sine2 = {{"type", "sine"}, {"amplitude", 0.015}, {"frequency", f2}};
  return nlohmann::json{
      {"name", name},
      {"system", "actuator"},
      {"parameters", {{"friction.coulomb_force", 1500.0}, {"cylinder.leakage_coefficient", 4e-11}}},
      {"effects", {{"coulomb_friction", true}, {"internal_leakage", true}}},
      {"duration", 1.0},
      {"sample_rate", 300},
      {"seed", seed},
      {"inputs", {{"u", {{"type", "sum"}, {"terms", {sine1, sine2}}}}}},
      {"sensors", {{"y", {{"noise", 5e-6}}}, {"pA", {{"noise", 3000.0}}}, {"pB", {{"noise", 3000.0}}}}},
      {"outputs", {"y", "pA", "pB"}}}
      .dump(2);
}

/// The baseline: no effects, the valve's flow coefficient and the oil's bulk modulus free.
constexpr const char* kConfig = R"({
  "model": "system",
  "options": {"system": "actuator", "method": "multiple_shooting"},
  "experiments": ["estimation.csv"],
  "validation": ["validation.csv"],
  "free": {"valve.flow_coefficient": {"start": 4.0e-6, "lower": 2e-6, "upper": 8e-6},
           "cylinder.bulk_modulus": {"start": 1.4e9, "lower": 0.7e9, "upper": 2.5e9}},
  "signals": {"y": {}, "pA": {}, "pB": {}},
  "solver": {"max_iterations": 40}
})";

/// Five cheap candidates (a second at most each), in the order --candidates gives them: the
/// diagnostics' order of the work breaks ties in this order.
const std::vector<std::string> kCandidates = {"transport_delay", "slew_rate_limit", "viscous_friction",
                                              "coulomb_friction", "internal_leakage"};

nlohmann::ordered_json diagnosis_without_timings(const fs::path& file) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(read(file));
  j.erase("wall_seconds");
  for (auto& round : j["rounds"])
    for (auto& candidate : round["candidates"]) candidate.erase("fit_seconds");
  return j;
}

/// Where the round's accepted effect stood in the order the refits were handed out (diagnostic
/// score, highest first, ties in --candidates order): the index of its task.
std::size_t task_of_accepted(const nlohmann::ordered_json& round) {
  std::vector<std::pair<double, std::size_t>> order;  // (-score, position in kCandidates)
  std::size_t accepted_position = 0;
  for (const auto& c : round["candidates"]) {
    const auto at = std::find(kCandidates.begin(), kCandidates.end(), c["effect"].get<std::string>());
    const std::size_t position = static_cast<std::size_t>(at - kCandidates.begin());
    order.emplace_back(-c["diagnostic_score"].get<double>(), position);
    if (c["effect"] == round["accepted"]) accepted_position = position;
  }
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t k = 0; k < order.size(); ++k)
    if (order[k].second == accepted_position) return k;
  return order.size();
}

TEST(MpiDiagnose, RanksWriteTheSameDiagnosisAsOneProcess) {
#ifndef HYDROID_WITH_MPI
  GTEST_SKIP() << "hydroid built without MPI (HYDROID_WITH_MPI off)";
#else
  const fs::path dir = fs::temp_directory_path() / ("hydroid_mpi_diagnose_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  write(dir / "estimation.spec.json", spec("estimation", 1.3, 3.7, 11));
  write(dir / "validation.spec.json", spec("validation", 2.1, 5.3, 12));
  write(dir / "diagnose.json", kConfig);
  for (const char* name : {"estimation", "validation"}) {
    const auto generated = test_support::run_hydroid("generate " + (dir / (std::string(name) + ".spec.json")).string() +
                                                     " -o " + dir.string());
    ASSERT_EQ(generated.code, 0) << generated.output;
  }
  std::string candidates;
  for (const auto& c : kCandidates) candidates += (candidates.empty() ? "" : ",") + c;
  auto arguments = [&](const std::string& run) {
    return "diagnose " + (dir / "diagnose.json").string() + " --max-effects 2 --candidates " + candidates +
           " --json " + (dir / (run + ".json")).string() + " -o " + (dir / (run + ".params.json")).string();
  };

  const auto serial = test_support::run_hydroid(arguments("serial") + " --quiet");
  ASSERT_EQ(serial.code, 0) << serial.output;
  const nlohmann::ordered_json reference = diagnosis_without_timings(dir / "serial.json");
  ASSERT_EQ(reference["accepted"], nlohmann::ordered_json::array({"internal_leakage", "coulomb_friction"}))
      << reference.dump(2);
  // Under -n 3 round 1's accepted refit runs on rank 1 (task i runs on rank i mod N).
  EXPECT_EQ(task_of_accepted(reference["rounds"][0]) % 3, 1u);

  for (int ranks : {2, 3}) {
    const std::string run = "ranks" + std::to_string(ranks);
    const auto distributed = test_support::run_hydroid_on_ranks(MPIEXEC, ranks, arguments(run));
    ASSERT_EQ(distributed.code, 0) << distributed.output;
    EXPECT_EQ(diagnosis_without_timings(dir / (run + ".json")).dump(2), reference.dump(2)) << ranks << " ranks";
    EXPECT_EQ(without_timings(dir / (run + ".params.json")).dump(2), without_timings(dir / "serial.params.json").dump(2))
        << ranks << " ranks";
    // Rank 0 alone prints: the summary once, every candidate's progress line once per round.
    const std::string& out = distributed.output;
    auto count = [&](const std::string& what) {
      std::size_t n = 0;
      for (std::size_t at = out.find(what); at != std::string::npos; at = out.find(what, at + 1)) ++n;
      return n;
    };
    EXPECT_EQ(count("hydroid diagnose (actuator)"), 1u) << out;
    EXPECT_EQ(count("  round 1: slew_rate_limit ("), 1u) << out;
    EXPECT_EQ(count("  round 2: viscous_friction ("), 1u) << out;
  }
  fs::remove_all(dir);
#endif
}

}  // namespace
}  // namespace hydroid
