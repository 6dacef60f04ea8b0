// hydroid diagnose on one 10 s actuator experiment (200 Hz, hidden Coulomb friction): the baseline
// fit plus the full candidate library (11 effects) refitted on both cores, one round. Prints the wall
// time (target < 2 min on 2 cores) and the summary.
//
//   build-xxx/bench/bench_diagnose [--benchmark_...]

#include <benchmark/benchmark.h>

#include <chrono>
#include <iostream>

#include "tests/diagnosis/synthetic_case.h"

namespace {

void BM_DiagnoseActuator10s(benchmark::State& state) {
  using namespace hydroid;
  const auto c = diagnosis::testing::actuator_case("bench actuator coulomb 10 s", {Effect::coulomb_friction},
                                                   {{"friction.coulomb_force", 2200.0}}, 10.0, 200.0, 7);
  for (auto _ : state) {
    diagnosis::DiagnoseOptions o;
    o.threads = 2;
    o.max_accepted = 1;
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
BENCHMARK(BM_DiagnoseActuator10s)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
