#pragma once
// The default RK4 step, chosen from the system itself: the eigenvalues of the state Jacobian at the
// initial state (Jet Jacobian through the system's derivatives(), Eigen::EigenSolver) bound the
// step at which explicit RK4 stays stable.
//
// Rule: h_stable = stability_limit / |lambda|_max with stability_limit = 2.0 by default. RK4's
// stability region reaches -2.785 on the negative real axis and +-2.828 on the imaginary axis and
// contains the whole closed left half-disc of radius 2.61 (checked numerically: the smallest
// boundary radius for Re(z) <= 0 is 2.616), so |lambda| h <= 2 is stable for every eigenvalue with
// Re(lambda) <= 0 with a margin of >= 30 %, which absorbs moderate changes of the
// Jacobian along the trajectory (pressure-dependent stiffness, valve opening). The step used is
// the largest divisor of the sample period not above h_stable: h = period / ceil(period / h_stable),
// so outputs fall exactly on the samples.
//
// Limits: the eigenvalues are those of the initial state; a system whose fastest mode speeds up a
// lot later (a chamber emptying towards its dead volume) may still need --step or the divergence
// guard will say so. Stability is not accuracy: a mode at |lambda| h = 2 is strongly damped by RK4;
// modes that matter for a fit should have |lambda| h << 1 (check by halving the step).

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "ident/simulation/system_jacobian.h"
#include "models/system/input_source.h"
#include "models/system/rk4.h"

namespace hydroid {

struct StepChoiceOptions {
  /// |lambda|_max * h_stable, in (0, 2.6] (RK4 is stable in the left half-disc of radius 2.61).
  /// 2.0 keeps a >= 30 % margin.
  double stability_limit = 2.0;
  /// Upper bound of the step [s] regardless of eigenvalues; 0 = the sample period.
  double max_step = 0.0;

  std::string Validate() const {
    if (!(stability_limit > 0.0 && stability_limit <= 2.6))
      return "StepChoiceOptions: stability_limit must be in (0, 2.6] (RK4's stable left half-disc)";
    if (!(max_step >= 0.0)) return "StepChoiceOptions: max_step must be >= 0";
    return "";
  }
};

struct StepChoice {
  std::complex<double> fastest_eigenvalue;  ///< [1/s] the eigenvalue of largest modulus at the initial state
  double stable_step = 0.0;                 ///< [s] stability_limit / |lambda|_max (inf if all eigenvalues are 0)
  double step = 0.0;                        ///< [s] the step to use: a divisor of the sample period
  int substeps = 1;                         ///< sample period / step
  std::vector<std::complex<double>> eigenvalues;  ///< all, for reports
};

/// Eigenvalues of the state Jacobian at (t, state).
template <typename S>
std::vector<std::complex<double>> system_eigenvalues(const S& system, double t, const double* state,
                                                     const double* params, const InputTable& inputs);

/// Step choice at the system's initial state at inputs.time.front() (or at `state` if given), for
/// data sampled every `sample_period` seconds.
template <typename S>
StepChoice choose_rk4_step(const S& system, const double* params, const InputTable& inputs, double sample_period,
                           const StepChoiceOptions& options = {}, const double* state = nullptr);

// ---------------------------------------------------------------------------------------------
// Implementation
// ---------------------------------------------------------------------------------------------

template <typename S>
std::vector<std::complex<double>> system_eigenvalues(const S& system, double t, const double* state,
                                                     const double* params, const InputTable& inputs) {
  Eigen::MatrixXd jacobian;
  system_jacobian(system, t, state, params, inputs, &jacobian);
  std::vector<std::complex<double>> out;
  if (jacobian.size() == 0) return out;
  Eigen::EigenSolver<Eigen::MatrixXd> solver(jacobian, /*computeEigenvectors=*/false);
  for (int i = 0; i < solver.eigenvalues().size(); ++i) out.push_back(solver.eigenvalues()(i));
  return out;
}

template <typename S>
StepChoice choose_rk4_step(const S& system, const double* params, const InputTable& inputs, double sample_period,
                           const StepChoiceOptions& options, const double* state) {
  const std::size_t n = S::declaration().states.size();
  const double t0 = inputs.time.front();
  std::vector<double> x(n);
  if (state != nullptr) {
    x.assign(state, state + n);
  } else {
    system.initial_state(t0, params, InputSource<double>(inputs), x.data());
  }
  StepChoice choice;
  choice.eigenvalues = system_eigenvalues(system, t0, x.data(), params, inputs);
  double largest = 0.0;
  for (const auto& lambda : choice.eigenvalues) {
    if (std::abs(lambda) > largest) {
      largest = std::abs(lambda);
      choice.fastest_eigenvalue = lambda;
    }
  }
  choice.stable_step = largest > 0.0 ? options.stability_limit / largest : HUGE_VAL;
  double bound = choice.stable_step;
  if (options.max_step > 0.0) bound = std::min(bound, options.max_step);
  choice.substeps = rk4_substeps(sample_period, std::isfinite(bound) ? bound : 0.0);
  choice.step = sample_period / choice.substeps;
  return choice;
}

}  // namespace hydroid
