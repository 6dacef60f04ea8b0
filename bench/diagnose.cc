// hydroid diagnose, the baseline fit plus the full candidate library refitted on both cores, one
// round, hidden Coulomb friction: the issue-14 full-length records (a 10 s, 2 kHz actuator record,
// 11 candidates; a 15 s, 1 kHz closed-loop boom staircase, 9 candidates; target < 60 s each on 2
// cores) and the earlier 10 s records (actuator 200 Hz, boom 250 Hz open loop; target < 2 min).
// Prints per-candidate wall times and fit costs, and the summary.
//
//   build-xxx/bench/bench_diagnose [--benchmark_...]

#include <benchmark/benchmark.h>

#include <chrono>
#include <iostream>

#include "tests/testing/synthetic_case.h"

namespace {

void run_diagnosis(benchmark::State& state, const hydroid::diagnosis::testing::Case& c) {
  using namespace hydroid;
  for (auto _ : state) {
    diagnosis::DiagnoseOptions o;
    o.threads = 2;
    o.max_accepted = 1;
    o.progress = &std::cout;  // per-candidate wall times
    const auto t0 = std::chrono::steady_clock::now();
    const diagnosis::DiagnosisResult r = diagnosis::diagnose(c.setup, o);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << diagnosis::format_summary(r);
    std::cout << "wall time: " << wall << " s for baseline + " << r.rounds.front().candidates.size()
              << " candidate refits (2 threads)\n";
    state.counters["wall_s"] = wall;
    state.counters["candidates"] = static_cast<double>(r.rounds.front().candidates.size());
  }
}

void BM_DiagnoseActuator10s(benchmark::State& state) {
  using namespace hydroid;
  run_diagnosis(state, diagnosis::testing::actuator_case("bench actuator coulomb 10 s", {Effect::coulomb_friction},
                                                         {{"friction.coulomb_force", 2200.0}}, 10.0, 200.0, 7));
}

void BM_DiagnoseBoom10s(benchmark::State& state) {
  using namespace hydroid;
  run_diagnosis(state, diagnosis::testing::boom_case("bench boom coulomb 10 s", {Effect::coulomb_friction},
                                                     {{"friction.coulomb_force", 6000.0}}, 10.0, 250.0, 8));
}

// The issue-14 targets: full-length records (< 60 s each on 2 cores).
void BM_DiagnoseActuator10s2kHz(benchmark::State& state) {
  using namespace hydroid;
  run_diagnosis(state, diagnosis::testing::actuator_case("bench actuator coulomb 10 s 2 kHz", {Effect::coulomb_friction},
                                                         {{"friction.coulomb_force", 2200.0}}, 10.0, 2000.0, 7));
}

void BM_DiagnoseBoomClosedLoop15s1kHz(benchmark::State& state) {
  using namespace hydroid;
  run_diagnosis(state, diagnosis::testing::boom_closed_loop_case("bench boom closed loop coulomb 15 s 1 kHz",
                                                                 {Effect::coulomb_friction},
                                                                 {{"friction.coulomb_force", 6000.0}}, 15.0, 1000.0, 8));
}

BENCHMARK(BM_DiagnoseActuator10s2kHz)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_DiagnoseBoomClosedLoop15s1kHz)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_DiagnoseActuator10s)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_DiagnoseBoom10s)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
