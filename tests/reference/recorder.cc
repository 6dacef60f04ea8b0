#include "tests/reference/recorder.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace hydroid::reference {

Recording record(Plant& plant, const std::function<double(double)>& command, const RecordingOptions& options) {
  const std::size_t n = static_cast<std::size_t>(std::llround(options.duration * options.rate));
  const double period = 1.0 / options.rate;
  Recording rec;
  rec.command_name = plant.command_name();
  HeldCommand held;
  held.period = period;
  for (std::size_t k = 0; k <= n; ++k) {
    rec.time.push_back(static_cast<double>(k) * period);
    held.samples.push_back(command(rec.time.back()));
  }
  rec.command = held.samples;
  plant.set_command(&held);

  // Which outputs the sensors read, and the filter states appended to the rig's.
  const std::vector<std::string> names = plant.output_names();
  auto output_index = [&](const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw std::invalid_argument("record: the rig has no output '" + name + "'");
    return static_cast<std::size_t>(it - names.begin());
  };
  std::vector<std::size_t> filtered;  // output index per filter state
  for (const Sensor& s : options.sensors)
    if (s.filtered) filtered.push_back(output_index(s.output));
  const std::size_t n_plant = plant.state_size();
  const double tau = 1.0 / (2.0 * M_PI * options.filter_cutoff);
  std::vector<double> scratch(names.size());
  auto rhs = [&](double t, const double* y, double* dy) {
    if (filtered.empty()) return plant.derivatives(t, y, dy);
    plant.derivatives_and_outputs(t, y, dy, scratch.data());
    for (std::size_t j = 0; j < filtered.size(); ++j)
      dy[n_plant + j] = (scratch[filtered[j]] - y[n_plant + j]) / tau;
  };

  plant.set_interval(0.0, period);
  std::vector<double> y = plant.rest_state();
  if (y.size() != n_plant) throw std::logic_error("record: rest state of the wrong size");
  plant.outputs(0.0, y.data(), scratch.data());
  std::vector<double> scales = plant.state_scales();
  for (std::size_t j = 0; j < filtered.size(); ++j) {
    y.push_back(scratch[filtered[j]]);  // filters at rest
    scales.push_back(std::max(std::abs(scratch[filtered[j]]), 1.0) * 1e-2);
  }
  AdaptiveOptions integration = options.integrator;
  integration.max_step = std::min({integration.max_step, plant.max_step(), period});
  DormandPrince integrator(rhs, scales, integration);
  plant.accepted_step(0.0, y.data());
  const StepObserver observer = [&](double t, const double* state) { plant.accepted_step(t, state); };

  // Breakpoints: the sample instants and, with a delay D, the instants t_k + D where the delayed
  // held command jumps.
  std::vector<double> breaks = rec.time;
  const double delay = plant.command_delay();
  if (delay > 0.0)
    for (std::size_t k = 0; k <= n; ++k)
      if (rec.time[k] + delay < rec.time.back()) breaks.push_back(rec.time[k] + delay);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end(), [](double a, double b) { return b - a < 1e-12; }),
               breaks.end());

  for (const std::string& name : names) rec.exact[name].reserve(n + 1);
  std::vector<std::vector<double>> clean(options.sensors.size());
  auto sample = [&](double t) {
    plant.set_interval(t, t + period);  // a held output at t_k reads sample k
    plant.outputs(t, y.data(), scratch.data());
    for (std::size_t i = 0; i < names.size(); ++i) rec.exact[names[i]].push_back(scratch[i]);
    std::size_t f = 0;
    for (std::size_t s = 0; s < options.sensors.size(); ++s) {
      const Sensor& sensor = options.sensors[s];
      clean[s].push_back(sensor.filtered ? y[n_plant + f++] : scratch[output_index(sensor.output)]);
    }
  };
  std::size_t next_sample = 0;
  for (std::size_t b = 0; b < breaks.size(); ++b) {
    if (next_sample <= n && std::abs(breaks[b] - rec.time[next_sample]) < 1e-12) {
      sample(rec.time[next_sample]);
      ++next_sample;
    }
    if (b + 1 == breaks.size()) break;
    plant.set_interval(breaks[b], breaks[b + 1]);
    integrator.integrate(breaks[b], breaks[b + 1], y, observer);
  }
  if (next_sample != n + 1) throw std::logic_error("record: samples and breakpoints out of step");

  std::mt19937_64 rng(options.seed);
  for (std::size_t s = 0; s < options.sensors.size(); ++s) {
    const Sensor& sensor = options.sensors[s];
    std::normal_distribution<double> noise(0.0, sensor.sigma);
    std::vector<double>& out = rec.measured[sensor.output];
    for (double v : clean[s]) out.push_back(sensor.sigma > 0.0 ? v + noise(rng) : v);
    rec.sigma[sensor.output] = sensor.sigma;
  }
  rec.statistics = integrator.statistics();
  return rec;
}

}  // namespace hydroid::reference
