#pragma once
// The Jacobian of a system's state derivatives, d(state_dot)/d(state) and d(state_dot)/dt, by
// automatic differentiation with ceres::Jet through the system's own templated derivatives() --
// the same code path that simulates and fits, so there is no hand-written Jacobian to drift.
//
// Used by the Rosenbrock reference integrator (ident/simulation/rosenbrock.h) and by the default
// step choice (ident/simulation/step_choice.h).

#include <ceres/jet.h>

#include <Eigen/Dense>
#include <vector>

#include "models/system/input_source.h"

namespace hydroid {

/// J(i, j) = d state_dot_i / d state_j at (t, state); `dfdt` (optional) = d state_dot / dt at fixed
/// state (nonzero through time-varying inputs). Evaluated column by column with Jet<double, 1>
/// (n + 1 evaluations of derivatives()), exact up to rounding.
template <typename S>
void system_jacobian(const S& system, double t, const double* state, const double* params, const InputTable& inputs,
                     Eigen::MatrixXd* jacobian, Eigen::VectorXd* dfdt = nullptr);

// ---------------------------------------------------------------------------------------------
// Implementation
// ---------------------------------------------------------------------------------------------

template <typename S>
void system_jacobian(const S& system, double t, const double* state, const double* params, const InputTable& inputs,
                     Eigen::MatrixXd* jacobian, Eigen::VectorXd* dfdt) {
  using Jet = ceres::Jet<double, 1>;
  const auto& declaration = S::declaration();
  const int n = static_cast<int>(declaration.states.size());
  const std::size_t n_params = declaration.parameters.size();
  std::vector<Jet> p(n_params), x(n), xdot(n);
  for (std::size_t i = 0; i < n_params; ++i) p[i] = Jet(params[i]);
  const InputSource<Jet> source(inputs);
  jacobian->resize(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) x[i] = i == j ? Jet(state[i], 0) : Jet(state[i]);
    system.derivatives(Jet(t), x.data(), p.data(), source, xdot.data());
    for (int i = 0; i < n; ++i) (*jacobian)(i, j) = xdot[i].v[0];
  }
  if (dfdt != nullptr) {
    dfdt->resize(n);
    for (int i = 0; i < n; ++i) x[i] = Jet(state[i]);
    system.derivatives(Jet(t, 0), x.data(), p.data(), source, xdot.data());
    for (int i = 0; i < n; ++i) (*dfdt)(i) = xdot[i].v[0];
  }
}

}  // namespace hydroid
