#pragma once
// The reference integrator: adaptive, L-stable, for stiff hydraulics (oil columns with B/V ~ 1e12
// next to slow mechanics). Boost.Odeint's rosenbrock4 (Shampine's 4th-order Rosenbrock method with
// embedded 3rd-order error estimate) in its step-size controlled form, stepping onto every sample
// time (where the piecewise-linear inputs have their kinks); the Jacobian it needs
// comes from ceres::Jet through the system's own templated derivatives() (system_jacobian.h).
//
// It integrates scaled states z_i = x_i / scale_i (StateInfo::scale), so one absolute tolerance
// means the same relative precision for a pressure of 1e7 Pa and a position of 1e-2 m. Step error
// control: |err_i| <= abs_tolerance + rel_tolerance |z_i|.
//
// double only (the reference for generated data and for checking RK4); fits use rk4.h with Jets.
// Failures (divergence, too many steps, odeint's step-size underflow) come back as a status.

#include <boost/numeric/odeint.hpp>
#include <boost/numeric/ublas/matrix.hpp>
#include <boost/numeric/ublas/vector.hpp>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "ident/simulation/system_jacobian.h"
#include "models/system/input_source.h"
#include "models/system/trajectory.h"

namespace hydroid {

struct RosenbrockOptions {
  double abs_tolerance = 1e-8;    ///< on scaled states (x / scale): 1e-8 x scale absolute
  double rel_tolerance = 1e-8;    ///< relative
  double max_step = 0.0;          ///< [s] 0 = unlimited; set it to resolve short input features
  double initial_step = 1e-6;     ///< [s] first trial step (the controller adapts it at once)
  std::size_t max_evaluations = 50000000;  ///< derivative evaluations before giving up
  double divergence_factor = 1e6; ///< as Rk4Options::divergence_factor
  bool record_states = false;     ///< also fill Trajectory::states

  std::string Validate() const {
    if (!(abs_tolerance > 0.0) || !(rel_tolerance >= 0.0)) return "RosenbrockOptions: tolerances must be > 0";
    if (!(max_step >= 0.0)) return "RosenbrockOptions: max_step must be >= 0";
    if (!(initial_step > 0.0)) return "RosenbrockOptions: initial_step must be > 0";
    if (!(divergence_factor > 1.0)) return "RosenbrockOptions: divergence_factor must be > 1";
    return "";
  }
};

/// Simulates `system` with double parameters; same contract as simulate_rk4 (outputs at `times`,
/// initial state from system.initial_state unless given, status instead of NaN).
template <typename S>
SimulationStatus simulate_rosenbrock(const S& system, const double* params, const InputTable& inputs,
                                     const std::vector<double>& times, const RosenbrockOptions& options,
                                     Trajectory<double>* out, const double* initial_state = nullptr);

// ---------------------------------------------------------------------------------------------
// Implementation
// ---------------------------------------------------------------------------------------------

namespace rosenbrock_detail {

using Vector = boost::numeric::ublas::vector<double>;
using Matrix = boost::numeric::ublas::matrix<double>;

struct Abort {
  SimulationStatus status;
};

template <typename S>
struct Problem {
  const S& system;
  const double* params;
  const InputTable& inputs;
  const RosenbrockOptions& options;
  std::vector<double> scale;
  mutable std::vector<double> x, xdot;
  mutable std::size_t evaluations = 0;

  void unscale(const Vector& z) const {
    for (std::size_t i = 0; i < scale.size(); ++i) x[i] = z[i] * scale[i];
  }
  void check(double t) const {
    SimulationStatus status;
    if (detect_divergence(S::declaration(), x.data(), t, options.divergence_factor, &status)) throw Abort{status};
    if (++evaluations > options.max_evaluations) {
      status.ok = false;
      status.time = t;
      status.message = "simulation of '" + S::declaration().name + "' (rosenbrock) gave up at t = " +
                       system_detail::format_g(t) + " s after " + std::to_string(options.max_evaluations) +
                       " evaluations (extremely stiff or discontinuous: loosen the tolerances)";
      throw Abort{status};
    }
  }
  void derivatives(const Vector& z, Vector& dzdt, double t) const {
    unscale(z);
    check(t);
    system.derivatives(t, x.data(), params, InputSource<double>(inputs), xdot.data());
    for (std::size_t i = 0; i < scale.size(); ++i) dzdt[i] = xdot[i] / scale[i];
  }
  void jacobian(const Vector& z, Matrix& jz, double t, Vector& dzdt_dt) const {
    unscale(z);
    check(t);
    Eigen::MatrixXd j;
    Eigen::VectorXd dfdt;
    system_jacobian(system, t, x.data(), params, inputs, &j, &dfdt);
    const std::size_t n = scale.size();
    for (std::size_t r = 0; r < n; ++r) {
      for (std::size_t c = 0; c < n; ++c) jz(r, c) = j(r, c) * scale[c] / scale[r];
      dzdt_dt[r] = dfdt(r) / scale[r];
    }
  }
};

}  // namespace rosenbrock_detail

template <typename S>
SimulationStatus simulate_rosenbrock(const S& system, const double* params, const InputTable& inputs,
                                     const std::vector<double>& times, const RosenbrockOptions& options,
                                     Trajectory<double>* out, const double* initial_state) {
  namespace odeint = boost::numeric::odeint;
  using rosenbrock_detail::Matrix;
  using rosenbrock_detail::Vector;
  const SystemDeclaration& declaration = S::declaration();
  const std::size_t n = declaration.states.size();
  const std::size_t n_out = declaration.outputs.size();
  SimulationStatus status = begin_trajectory(declaration, "simulate_rosenbrock", options.Validate(), times, out);
  if (!status.ok) return status;

  rosenbrock_detail::Problem<S> problem{system, params, inputs, options, {}, std::vector<double>(n),
                                        std::vector<double>(n)};
  for (const auto& s : declaration.states) problem.scale.push_back(s.scale);

  std::vector<double> x0(n);
  const InputSource<double> source(inputs);
  if (initial_state != nullptr) {
    x0.assign(initial_state, initial_state + n);
  } else {
    system.initial_state(times.front(), params, source, x0.data());
  }
  if (detect_divergence(declaration, x0.data(), times.front(), options.divergence_factor, &status)) {
    status.message += " (initial state)";
    return status;
  }
  Vector z(n);
  for (std::size_t i = 0; i < n; ++i) z[i] = x0[i] / problem.scale[i];

  std::vector<double> x(n), y(n_out);
  auto observer = [&](const Vector& zk, double t) {
    for (std::size_t i = 0; i < n; ++i) x[i] = zk[i] * problem.scale[i];
    SimulationStatus bad;
    if (detect_divergence(declaration, x.data(), t, options.divergence_factor, &bad)) throw rosenbrock_detail::Abort{bad};
    system.outputs(t, x.data(), params, source, y.data());
    if (detect_bad_output(declaration, y.data(), t, &bad)) throw rosenbrock_detail::Abort{bad};
    out->time.push_back(t);
    out->outputs.insert(out->outputs.end(), y.begin(), y.end());
    if (options.record_states) out->states.insert(out->states.end(), x.begin(), x.end());
  };
  auto rhs = [&problem](const Vector& zz, Vector& dz, double t) { problem.derivatives(zz, dz, t); };
  auto jac = [&problem](const Vector& zz, Matrix& j, const double& t, Vector& dfdt) { problem.jacobian(zz, j, t, dfdt); };

  try {
    if (times.size() == 1) {
      observer(z, times.front());
    } else {
      // Controlled stepping that lands on every sample time (not dense output): the inputs are
      // linear between samples, so each kink of the right-hand side is a step boundary instead
      // of an error-control event inside a step (30x fewer steps on a valve system).
      auto stepper = options.max_step > 0.0
                         ? odeint::make_controlled(options.abs_tolerance, options.rel_tolerance, options.max_step,
                                                   odeint::rosenbrock4<double>())
                         : odeint::make_controlled(options.abs_tolerance, options.rel_tolerance,
                                                   odeint::rosenbrock4<double>());
      const double first = std::min(options.initial_step, times[1] - times[0]);
      status.steps = odeint::integrate_times(stepper, std::make_pair(rhs, jac), z, times.begin(), times.end(), first,
                                             observer);
    }
  } catch (const rosenbrock_detail::Abort& abort) {
    SimulationStatus failed = abort.status;
    failed.steps = status.steps;
    return failed;
  } catch (const std::exception& e) {  // odeint: step size underflow / no progress
    status.ok = false;
    status.time = out->time.empty() ? times.front() : out->time.back();
    status.message = "simulation of '" + declaration.name + "' (rosenbrock) failed after t = " +
                     system_detail::format_g(status.time) + " s: " + e.what();
    return status;
  }
  return status;
}

}  // namespace hydroid
