#pragma once
// What an integrator returns: a status (STYLE §12: a numerical outcome is a returned status with a
// reason, never an exception or a NaN) and the trajectory at the requested sample times.

#include <cmath>
#include <cstdio>
#include <cstddef>
#include <string>
#include <vector>

#include "models/system/declaration.h"
#include "models/system/input_source.h"

namespace hydroid {

struct SimulationStatus {
  bool ok = true;
  std::string message;      ///< empty when ok; else what happened, where and with which state
  double time = 0.0;        ///< [s] time of the failure (the end of the step that failed)
  std::string state;        ///< name of the offending state or output; empty if none in particular
  std::size_t steps = 0;    ///< integrator steps taken (accepted steps for adaptive integrators)
};

/// Outputs (and optionally states) at the sample times, row-major: one row per sample.
/// After a failure it holds the samples written before the failure (time.size() of them).
template <typename T>
struct Trajectory {
  std::vector<double> time;   ///< sample times written [s]
  std::size_t state_count = 0;
  std::size_t output_count = 0;
  std::vector<T> outputs;     ///< outputs[k * output_count + j]: output j at time[k]
  std::vector<T> states;      ///< states[k * state_count + i]; empty unless recorded

  std::size_t samples() const { return time.size(); }
  const T& output(std::size_t k, std::size_t j) const { return outputs[k * output_count + j]; }
  const T& state(std::size_t k, std::size_t i) const { return states[k * state_count + i]; }
  /// One output over all samples (copies).
  std::vector<T> output_signal(std::size_t j) const {
    std::vector<T> s(samples());
    for (std::size_t k = 0; k < samples(); ++k) s[k] = output(k, j);
    return s;
  }
};

namespace system_detail {
/// "%.6g" of a double, for messages.
inline std::string format_g(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}
}  // namespace system_detail

/// Shared start of the integrators: clears `out` and sizes it for `declaration`, then checks the
/// integrator's options (`invalid`: their Validate() text) and the sample times. Returns a failed
/// status naming `integrator` when the times are empty or not strictly increasing.
template <typename T>
SimulationStatus begin_trajectory(const SystemDeclaration& declaration, const char* integrator,
                                  const std::string& invalid, const std::vector<double>& times, Trajectory<T>* out) {
  SimulationStatus status;
  out->time.clear();
  out->outputs.clear();
  out->states.clear();
  out->state_count = declaration.states.size();
  out->output_count = declaration.outputs.size();
  if (!invalid.empty() || times.empty()) {
    status.ok = false;
    status.message = invalid.empty() ? std::string(integrator) + ": no sample times" : invalid;
    return status;
  }
  for (std::size_t k = 1; k < times.size(); ++k) {
    if (!(times[k] > times[k - 1])) {
      status.ok = false;
      status.time = times[k];
      status.message =
          std::string(integrator) + ": sample times not strictly increasing at sample " + std::to_string(k);
      return status;
    }
  }
  return status;
}

/// The divergence guard shared by the integrators: a state that is not finite (value or, for a
/// Jet, a derivative) or whose magnitude exceeds factor * StateInfo::scale counts as diverged.
/// Returns true and fills `status` (ok = false, time, state name, message) when diverged.
template <typename T>
bool detect_divergence(const SystemDeclaration& declaration, const T* state, double t, double factor,
                       SimulationStatus* status) {
  for (std::size_t i = 0; i < declaration.states.size(); ++i) {
    const StateInfo& info = declaration.states[i];
    const bool finite = all_finite(state[i]);
    const double value = scalar_value(state[i]);
    if (!finite || std::abs(value) > factor * info.scale) {
      status->ok = false;
      status->time = t;
      status->state = info.name;
      using system_detail::format_g;
      status->message = "simulation of '" + declaration.name + "' diverged at t = " + format_g(t) + " s: state " +
                        info.name + " = " + format_g(value) + " " + info.unit +
                        (finite ? " exceeds " + format_g(factor) + " x its scale " + format_g(info.scale) + " " +
                                      info.unit
                                : " is not finite") +
                        " (unstable parameters, or a step too large for the system: try a smaller --step or "
                        "--integrator rosenbrock)";
      return true;
    }
  }
  return false;
}

/// Same for the outputs (non-finite only: outputs have no declared scale).
template <typename T>
bool detect_bad_output(const SystemDeclaration& declaration, const T* out, double t, SimulationStatus* status) {
  for (std::size_t j = 0; j < declaration.outputs.size(); ++j) {
    if (!all_finite(out[j])) {
      status->ok = false;
      status->time = t;
      status->state = declaration.outputs[j].name;
      status->message = "simulation of '" + declaration.name + "': output " + declaration.outputs[j].name +
                        " is not finite at t = " + system_detail::format_g(t) + " s";
      return true;
    }
  }
  return false;
}

}  // namespace hydroid
