#pragma once
// A transducer read through a first-order anti-alias filter, as the analogue front end of a data
// acquisition system makes it (pressure transducers' amplifiers; a DAQ sampling at a few times the
// record rate):
//
//   tau dz/dt = y - z,   tau = 1 / (2 pi f_c)     (f_c the filter's -3 dB corner)
//
// A model's output y is known at the sample times only, so the filter is applied in sampled form,
// with y taken as linear between two samples (first-order hold), for which the update is exact:
//
//   z_k = a z_{k-1} + (1 - a) y_{k-1} + (1 - (tau / h)(1 - a)) (y_k - y_{k-1}),   a = exp(-h / tau)
//
// (h = t_k - t_{k-1}; any h, so jittered clocks are fine). Against the continuous filter of the
// true y the error comes from y's curvature within a sample only: a ramp is delayed by exactly tau
// once the start transient has decayed; a sine of angular frequency w has its phase lag atan(w tau)
// to O((w h)^2). The filter starts at rest on the first output (z_0 = y_0), as a record taken from
// rest does. Without a filter (f_c = 0, tau = 0) z = y.
//
// Templated on the scalar (y may be a ceres::Jet); tau and h are data (not fitted).

#include <cmath>

namespace hydroid {

/// Time constant [s] of a first-order filter with corner `cutoff` [Hz]; 0 (no filter) for cutoff 0.
inline double anti_alias_time_constant(double cutoff) {
  return cutoff > 0.0 ? 1.0 / (2.0 * M_PI * cutoff) : 0.0;
}

/// The filter's state along a sampled output: feed y_k with t_k in order, get z_k.
template <typename T>
class AntiAliasFilter {
 public:
  explicit AntiAliasFilter(double time_constant) : tau_(time_constant) {}

  T operator()(const T& y, double t) {
    if (!(tau_ > 0.0)) return y;
    if (!started_) {
      started_ = true;
      z_ = y;  // at rest on the first output
    } else {
      const double h = t - t_;
      const double one_minus_a = h > 0.0 ? -std::expm1(-h / tau_) : 0.0;  // 1 - a without cancellation
      const double ramp = h > 0.0 ? 1.0 - tau_ / h * one_minus_a : 0.0;
      z_ = (1.0 - one_minus_a) * z_ + one_minus_a * y_ + ramp * (y - y_);
    }
    y_ = y;
    t_ = t;
    return z_;
  }

 private:
  double tau_;
  bool started_ = false;
  T y_{}, z_{};
  double t_ = 0.0;
};

}  // namespace hydroid
