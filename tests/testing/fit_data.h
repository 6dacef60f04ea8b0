#pragma once
// Synthetic experiments for the system-fit tests and bench/system_fit.cc (library hydroid_testing),
// made by a DIFFERENT path than the fit uses: the adaptive Rosenbrock reference integrator
// (ident/simulation/rosenbrock.h, tolerances 1e-9 on the scaled states) at the true parameters,
// then seeded Gaussian sensor noise and constant sensor offsets on the outputs, and noise on
// measured inputs (the fit is driven by the noisy inputs).

#include <cmath>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "ident/data/experiment.h"
#include "ident/simulation/rosenbrock.h"
#include "ident/systems/builtin_system_templates.h"
#include "models/system/declaration.h"

namespace hydroid::testing {

struct SyntheticSpec {
  std::string label;                                  ///< Experiment::path
  std::vector<double> time;                           ///< [s]
  std::map<std::string, std::vector<double>> inputs;  ///< declared input -> clean samples (or 1 value)
  std::vector<std::string> outputs;                   ///< recorded outputs
  std::map<std::string, double> noise;                ///< signal (input or output) -> noise std [SI]
  std::map<std::string, double> offsets;              ///< output -> constant sensor offset [SI]
  unsigned seed = 1;
  double tolerance = 1e-9;
  /// state -> value [SI] over the system's consistent initial state (empty: start at rest)
  std::map<std::string, double> initial_state;
};

/// Multisine sum_k a sin(2 pi f_k t + phi_k) with phases from `seed`; zero at t = 0 when
/// `zero_start` (phases 0 then, a sum of sines).
std::vector<double> multisine(const std::vector<double>& t, const std::vector<double>& frequencies, double amplitude,
                              unsigned seed, bool zero_start = true);

/// 0, 1/rate, ..., duration (round(duration * rate) + 1 samples) [s].
std::vector<double> uniform_time(double duration, double rate);

template <typename S>
Experiment make_synthetic(const S& system, const std::vector<double>& truth, const SyntheticSpec& spec) {
  const SystemDeclaration& d = S::declaration();
  InputTable table;
  table.time = spec.time;
  for (const auto& in : d.inputs) {
    table.names.push_back(in.name);
    const auto it = spec.inputs.find(in.name);
    table.values.push_back(it == spec.inputs.end() ? std::vector<double>{} : it->second);
  }
  if (const std::string bad = table.Finalize(); !bad.empty()) throw std::logic_error(bad);
  RosenbrockOptions options;
  options.abs_tolerance = spec.tolerance;
  options.rel_tolerance = spec.tolerance;
  std::vector<double> x0(d.states.size());
  system.initial_state(spec.time.front(), truth.data(), InputSource<double>(table), x0.data());
  for (const auto& [name, value] : spec.initial_state) x0[d.state_index(name)] = value;
  Trajectory<double> out;
  const SimulationStatus status = simulate_rosenbrock(system, truth.data(), table, spec.time, options, &out, x0.data());
  if (!status.ok) throw std::logic_error("synthetic data: " + status.message);

  std::mt19937 rng(spec.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Experiment e;
  e.path = spec.label;
  e.time = spec.time;
  e.uniform_sampling = true;
  e.sample_period = (spec.time.back() - spec.time.front()) / static_cast<double>(spec.time.size() - 1);
  auto add = [&](const std::string& name, std::vector<double> values, const std::string& unit) {
    const double sigma = spec.noise.count(name) ? spec.noise.at(name) : 0.0;
    const double offset = spec.offsets.count(name) ? spec.offsets.at(name) : 0.0;
    for (double& v : values) v += offset + sigma * normal(rng);
    Signal s;
    s.name = name;
    s.source_column = name;
    s.values = std::move(values);
    s.si_unit = unit;
    s.noise_std = sigma;
    e.signals.push_back(std::move(s));
  };
  for (const auto& [name, values] : spec.inputs) {
    if (values.size() != spec.time.size()) continue;  // constant inputs are not recorded
    add(name, values, d.inputs[d.input_index(name)].unit);
  }
  for (const auto& name : spec.outputs) add(name, out.output_signal(d.output_index(name)), d.outputs[d.output_index(name)].unit);
  return e;
}

}  // namespace hydroid::testing
