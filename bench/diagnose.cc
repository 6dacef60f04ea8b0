// hydroid diagnose on one 10 s experiment of each system: the actuator (200 Hz, hidden Coulomb
// friction, 11 candidate effects) and the boom (250 Hz, hidden Coulomb friction, 9 candidates). The
// baseline fit plus the full candidate library refitted on both cores, one round. Prints the wall
// time (target < 2 min on 2 cores) and the summary.
//
//   build-xxx/bench/bench_diagnose [--benchmark_...]

#include <benchmark/benchmark.h>

#include <chrono>
#include <iostream>

#include "tests/diagnosis/synthetic_case.h"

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

BENCHMARK(BM_DiagnoseActuator10s)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_DiagnoseBoom10s)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
