#pragma once
// Embedded explicit Runge-Kutta 5(4) of Dormand and Prince (1980) with error control: the adaptive
// integrator of the reference simulators (tests/reference). Written for them, independent of
// hydroid's fixed-step RK4 (models/system/rk4.h) and its Rosenbrock integrator (ident/simulation).
//
//   k1 = f(t, y),  k_i = f(t + c_i h, y + h sum_j a_ij k_j)  (i = 2..7; k7 = f(t + h, y5): FSAL)
//   y5 = y + h sum b_i k_i      (5th order, the solution carried on: local extrapolation)
//   e  = h sum (b_i - b*_i) k_i (difference to the embedded 4th-order solution)
//   err = sqrt( mean_i ( e_i / (rel_tolerance (scale_i + max(|y_i|, |y5_i|))) )^2 )
// A step is accepted when err <= 1; the next step is h min(grow, max(shrink, safety err^(-0.14)
// err_previous^(0.08))) (PI control), not grown after a rejection, and h max(shrink, safety
// err^(-1/5)) after one. The tolerance of state i is therefore rel_tolerance times
// (scale_i + |y_i|): relative for large values, rel_tolerance scale_i near zero.
//
// integrate() advances exactly to t1 (the last step is shortened); callers integrate from breakpoint
// to breakpoint (a held command's sample instants), so the right-hand side is smooth inside every
// call. The step size is carried between calls.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace hydroid::reference {

struct AdaptiveOptions {
  double rel_tolerance = 1e-8;   ///< relative error per step (see the error norm above)
  double initial_step = 1e-5;    ///< [s] first trial step
  double max_step = 1e-3;        ///< [s] largest step
  double min_step = 1e-12;       ///< [s] below this the integration fails
  double safety = 0.9;           ///< step controller safety factor
  double shrink = 0.2;           ///< smallest step ratio after a rejection
  double grow = 5.0;             ///< largest step ratio after an acceptance
  long max_steps = 50'000'000;   ///< accepted + rejected steps per integrate() call
};

struct AdaptiveStatistics {
  long accepted = 0;
  long rejected = 0;
  long evaluations = 0;
  double smallest_step = 0.0;  ///< [s] smallest accepted step (0 before the first)
  double largest_step = 0.0;   ///< [s] largest accepted step
};

/// f(t, y, dy/dt): the right-hand side; y and dy have the state's size.
using RightHandSide = std::function<void(double t, const double* y, double* dydt)>;
/// Called after every accepted step with its end time and state (e.g. to record a delay history).
using StepObserver = std::function<void(double t, const double* y)>;

class DormandPrince {
 public:
  /// `scales` (> 0, one per state) set the absolute part of the tolerance (see header).
  DormandPrince(RightHandSide rhs, std::vector<double> scales, AdaptiveOptions options = {});

  /// Advances y from t0 to t1 (> t0). Throws std::runtime_error when the step falls below min_step
  /// or max_steps is exceeded (with t and the state index of the largest error).
  void integrate(double t0, double t1, std::vector<double>& y, const StepObserver& observer = {});

  const AdaptiveStatistics& statistics() const { return stats_; }
  double step() const { return h_; }

 private:
  RightHandSide rhs_;
  std::vector<double> scales_;
  AdaptiveOptions options_;
  AdaptiveStatistics stats_;
  double h_;
  double previous_error_ = 1e-4;  ///< of the last accepted step (PI control)
  std::vector<std::vector<double>> k_;
  std::vector<double> stage_, y5_;
};

}  // namespace hydroid::reference
