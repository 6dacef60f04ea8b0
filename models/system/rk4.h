#pragma once
// Fixed-step classical Runge-Kutta (RK4) over any system of the concept in models/system/system.h,
// templated on the scalar: double for fast simulation, ceres::Jet for whole-trajectory fits (the
// derivative of every output sample with respect to every parameter comes out of the same loop).
//
// Steps: each sample interval [t_k, t_k+1] is cut into m_k = ceil((t_k+1 - t_k) / max_step) equal
// substeps, so outputs are written exactly at the sample times and no interpolation of the
// solution is needed (for uniform data the step is a divisor of the sample period). Choose max_step
// with ident/simulation/step_choice.h (from the system's fastest Jacobian eigenvalue) -- RK4 is
// explicit and goes unstable once |lambda| h leaves its stability region (-2.785 on the real axis,
// +-2.828 on the imaginary axis).
//
// Divergence guard: after every substep every state is checked (trajectory.h): not finite, or
// |x_i| > divergence_factor * scale_i -> the function returns a failed SimulationStatus naming the
// time and the state; nothing after that is computed, no NaN reaches the caller.
//
// Accuracy: global error O(h^4) for smooth right-hand sides. Linear inputs are piecewise linear
// (InputSource), so the right-hand side has kinks at the samples; with substeps aligned to the
// samples every kink falls on a step boundary and fourth order is kept. Zero-order-held inputs jump
// at the samples: every stage reads them through InputSource::within_step(step), so the whole step
// sees the value held over it (the jump is a step boundary, exact), and a delayed read sees the
// held signal's average over the delayed step (input_source.h).

#include <cmath>
#include <string>
#include <vector>

#include "models/system/declaration.h"
#include "models/system/input_source.h"
#include "models/system/system.h"
#include "models/system/trajectory.h"

namespace hydroid {

struct Rk4Options {
  /// Largest integrator step [s]. 0 = one step per sample interval. Each interval gets
  /// ceil(interval / max_step) equal substeps.
  double max_step = 0.0;
  /// A state beyond divergence_factor times its declared scale counts as diverged.
  double divergence_factor = 1e6;
  /// Also record the states at the sample times (Trajectory::states).
  bool record_states = false;

  /// "" when usable, else the problem.
  std::string Validate() const {
    if (!(max_step >= 0.0) || !std::isfinite(max_step)) return "Rk4Options: max_step must be finite and >= 0";
    if (!(divergence_factor > 1.0)) return "Rk4Options: divergence_factor must be > 1";
    return "";
  }
};

/// Number of equal substeps for an interval `interval` [s] so that none exceeds `max_step` (0 = 1).
/// A relative slack of 1e-9 keeps e.g. 1e-3 / 2.5e-4 at 4, not 5.
inline int rk4_substeps(double interval, double max_step) {
  if (!(max_step > 0.0)) return 1;
  const double ratio = interval / max_step;
  const double n = std::ceil(ratio * (1.0 - 1e-9));
  return n < 1.0 ? 1 : static_cast<int>(n);
}

/// Simulates `system` from times.front() to times.back(), writing outputs at each of `times`
/// (strictly increasing, >= 1 sample). The initial state is system.initial_state(t0, ...) unless
/// `initial_state` is given (declaration().states.size() values). `out` is overwritten.
template <typename S, typename T>
SimulationStatus simulate_rk4(const S& system, const T* params, const InputSource<T>& inputs,
                              const std::vector<double>& times, const Rk4Options& options, Trajectory<T>* out,
                              const T* initial_state = nullptr);

// ---------------------------------------------------------------------------------------------
// Implementation
// ---------------------------------------------------------------------------------------------

template <typename S, typename T>
SimulationStatus simulate_rk4(const S& system, const T* params, const InputSource<T>& inputs,
                              const std::vector<double>& times, const Rk4Options& options, Trajectory<T>* out,
                              const T* initial_state) {
  const SystemDeclaration& declaration = S::declaration();
  const std::size_t n = declaration.states.size();
  const std::size_t n_out = declaration.outputs.size();
  SimulationStatus status = begin_trajectory(declaration, "simulate_rk4", options.Validate(), times, out);
  if (!status.ok) return status;

  out->time.reserve(times.size());
  out->outputs.reserve(times.size() * n_out);
  if (options.record_states) out->states.reserve(times.size() * n);

  std::vector<T> x(n), k1(n), k2(n), k3(n), k4(n), stage(n), y(n_out);
  const double t0 = times.front();
  if (initial_state != nullptr) {
    for (std::size_t i = 0; i < n; ++i) x[i] = initial_state[i];
  } else {
    system.initial_state(T(t0), params, inputs, x.data());
  }
  if (detect_divergence(declaration, x.data(), t0, options.divergence_factor, &status)) {
    status.message += " (initial state)";
    return status;
  }

  // With outputs_and_derivatives (system.h), a sample's evaluation also gives the next step's k1.
  constexpr bool combined = system_detail::has_outputs_and_derivatives<S, T>::value;
  bool k1_at_sample = false;
  // First substep after sample k: [times[k], first_step_end(k)].
  auto first_step_end = [&](std::size_t k) {
    if (k + 1 >= times.size()) return times[k];
    const int m = rk4_substeps(times[k + 1] - times[k], options.max_step);
    return m == 1 ? times[k + 1] : times[k] + (times[k + 1] - times[k]) / m;
  };
  auto write_sample = [&](std::size_t k) -> bool {
    const double t = times[k];
    if constexpr (combined) {
      // The outputs at the sample and k1 of the step that starts there, read as that step's stage.
      system.outputs_and_derivatives(T(t), x.data(), params, inputs.within_step(t, first_step_end(k), t), y.data(),
                                     k1.data());
      k1_at_sample = true;
    } else {
      system.outputs(T(t), x.data(), params, inputs, y.data());
    }
    if (detect_bad_output(declaration, y.data(), t, &status)) return false;
    out->time.push_back(t);
    out->outputs.insert(out->outputs.end(), y.begin(), y.end());
    if (options.record_states) out->states.insert(out->states.end(), x.begin(), x.end());
    return true;
  };
  if (!write_sample(0)) return status;

  for (std::size_t k = 0; k + 1 < times.size(); ++k) {
    const double interval = times[k + 1] - times[k];
    const int m = rk4_substeps(interval, options.max_step);
    const double h = interval / m;
    for (int s = 0; s < m; ++s) {
      const double t = times[k] + s * h;
      const double t_end = s + 1 == m ? times[k + 1] : times[k] + (s + 1) * h;
      const double half = 0.5 * h;
      const InputSource<T> at_begin = inputs.within_step(t, t_end, t);
      const InputSource<T> at_middle = inputs.within_step(t, t_end, t + half);
      const InputSource<T> at_end = inputs.within_step(t, t_end, t_end);
      if (!(s == 0 && k1_at_sample)) system.derivatives(T(t), x.data(), params, at_begin, k1.data());
      k1_at_sample = false;
      for (std::size_t i = 0; i < n; ++i) stage[i] = x[i] + half * k1[i];
      system.derivatives(T(t + half), stage.data(), params, at_middle, k2.data());
      for (std::size_t i = 0; i < n; ++i) stage[i] = x[i] + half * k2[i];
      system.derivatives(T(t + half), stage.data(), params, at_middle, k3.data());
      for (std::size_t i = 0; i < n; ++i) stage[i] = x[i] + h * k3[i];
      system.derivatives(T(t_end), stage.data(), params, at_end, k4.data());
      const double sixth = h / 6.0;
      for (std::size_t i = 0; i < n; ++i) x[i] += sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
      ++status.steps;
      if (detect_divergence(declaration, x.data(), t_end, options.divergence_factor, &status)) return status;
    }
    if (!write_sample(k + 1)) return status;
  }
  return status;
}

}  // namespace hydroid
