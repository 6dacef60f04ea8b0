#pragma once
// What a reference rig (boom_reference.h, actuator_reference.h) offers the recorder (recorder.h):
// its state, right-hand side and outputs, and the command a digital controller writes.
//
// The command is zero-order held: sample k's value applies on [t_k, t_k+1). The recorder integrates
// from breakpoint to breakpoint (the sample instants t_k and, with a transport delay D, t_k + D) and
// tells the rig the interval it integrates (set_interval), so a held read inside one call is one
// constant value, also at the interval's ends, where a time-based lookup would jump.

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace hydroid::reference {

/// A command sampled at t_k = k period (k = 0..n) and held.
struct HeldCommand {
  double period = 1.0;
  std::vector<double> samples;

  /// The held value at t: sample floor(t / period), the first before the grid, the last after it.
  double at(double t) const {
    const double k = std::floor(t / period + 1e-9);  // t_k itself belongs to sample k
    if (k <= 0.0) return samples.front();
    const std::size_t i = static_cast<std::size_t>(k);
    return i < samples.size() ? samples[i] : samples.back();
  }
};

class Plant {
 public:
  virtual ~Plant() = default;

  virtual std::size_t state_size() const = 0;
  /// Typical magnitude of every state (> 0): the integrator's absolute tolerance scale.
  virtual std::vector<double> state_scales() const = 0;
  virtual std::vector<std::string> output_names() const = 0;
  /// Name of the held command in a recording ("u" or "theta_ref").
  virtual std::string command_name() const = 0;

  virtual void derivatives(double t, const double* y, double* dydt) const = 0;
  virtual void outputs(double t, const double* y, double* out) const = 0;
  /// Both from one evaluation (the recorder's anti-alias filters read outputs at every stage).
  virtual void derivatives_and_outputs(double t, const double* y, double* dydt, double* out) const {
    derivatives(t, y, dydt);
    outputs(t, y, out);
  }
  /// The rig at rest (every derivative 0 but a creeping joint angle) under the command's first sample.
  virtual std::vector<double> rest_state() const = 0;

  /// Transport delay of the held command [s] (0: none); the recorder adds breakpoints t_k + D.
  virtual double command_delay() const = 0;
  /// Largest integrator step the rig allows [s] (a delay history needs steps below the delay).
  virtual double max_step() const = 0;
  /// After every accepted step (and once at t0 with the rest state): for a delay history.
  virtual void accepted_step(double /*t*/, const double* /*y*/) {}

  void set_command(const HeldCommand* command) { command_ = command; }
  /// The breakpoint interval [a, b] being integrated (held reads use its midpoint).
  void set_interval(double a, double b) { interval_mid_ = 0.5 * (a + b); }

 protected:
  /// The held command delayed by `delay`: constant over the current interval.
  double held_command(double delay) const { return command_->at(interval_mid_ - delay); }

 private:
  const HeldCommand* command_ = nullptr;
  double interval_mid_ = 0.0;
};

}  // namespace hydroid::reference
