#pragma once
// The input signals of a simulation, readable at any time by a system.
//
// InputTable holds sampled input signals (double, SI) on one time grid, one column per declared
// input in declaration order. A column is either one value per time sample, or a single value (a
// constant input, e.g. a regulated supply pressure), or empty (an input the chosen mode does not
// read; reading it is a programmer error and returns 0).
//
// Each column has a hold (models/system/input_hold.h; InputTable::holds, linear when not given):
//   linear      inputs(i, t) interpolates column i linearly between samples. t is a T, so a fitted
//               transport delay D gets its derivative: inputs(i, t - D) has d/dD = -(slope of the
//               segment containing t - D).
//   zero_order  sample k's value holds over [t_k, t_k+1). Read from inside an integrator step
//               (InputSource::within_step, which simulate_rk4 uses for every stage), the value is
//               the AVERAGE over the step [a, b] of the held signal shifted by the read's delay
//               D = stage time - t:  (1/(b-a)) * integral_{a-D}^{b-D} u_held(s) ds.
//               Undelayed reads (D = 0) give exactly the held value of the step's sample interval,
//               also at the step's end (k4 of RK4 sees the value held over the step, not the next
//               sample's: the hold's jump sits on the step boundary, never inside a stage). A
//               delayed read is exact in area per step and continuous in D, with
//               d/dD = -(u_held(b-D) - u_held(a-D)) / (b-a), so a fitted delay keeps a gradient;
//               its error against the exactly shifted staircase is the position of the jump
//               inside the step: at most one step's share of one jump, O(h) per jump, and zero
//               whenever D is a multiple of the step. Outside a step (initial_state, an adaptive
//               integrator's stages, outputs() of a system without outputs_and_derivatives) the
//               read is the held value itself (right-continuous: at t_k the value of sample k);
//               simulate_rk4's combined outputs_and_derivatives reads as the first stage of the
//               step that starts at the sample, which is the same value unless the read is delayed.
// Both holds keep the first/last value outside the grid.
//
//   template <typename T> void derivatives(T t, const T* x, const T* p, const InputSource<T>& in, T* xdot) const {
//     const T u = in(kInputU, t - p[kDelay]);   // delayed valve command
//     ...
//   }
//
// Also here: scalar_value(x) (the double part of a double or a ceres::Jet, for locating a sample
// interval or for the divergence guard only -- never for physics) and all_finite(x).

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "models/system/input_hold.h"

namespace hydroid {

/// The double part of a double or of a (nested) ceres::Jet. For bookkeeping only (which sample
/// interval, has the state diverged); physics must never branch on it (STYLE §8).
template <typename T>
double scalar_value(const T& x) {
  if constexpr (std::is_arithmetic_v<T>) {
    return static_cast<double>(x);
  } else {
    return scalar_value(x.a);
  }
}

/// True if the value and, for a Jet, every derivative part are finite.
template <typename T>
bool all_finite(const T& x) {
  if constexpr (std::is_arithmetic_v<T>) {
    return std::isfinite(x);
  } else {
    if (!all_finite(x.a)) return false;
    for (int i = 0; i < x.v.size(); ++i) {
      if (!all_finite(x.v[i])) return false;
    }
    return true;
  }
}

// ---------------------------------------------------------------------------------------------
// Declarations
// ---------------------------------------------------------------------------------------------

struct InputTable {
  InputTable() = default;
  /// Call Finalize() after construction (or after filling the members) to check the shape and
  /// enable the O(1) lookup; without it lookups fall back to binary search.
  InputTable(std::vector<std::string> names_, std::vector<double> time_, std::vector<std::vector<double>> values_)
      : names(std::move(names_)), time(std::move(time_)), values(std::move(values_)) {}

  std::vector<std::string> names;           ///< declared input names, declaration order
  std::vector<double> time;                 ///< t [s], strictly increasing, >= 1 sample
  std::vector<std::vector<double>> values;  ///< values[input]: time.size() values, or 1 (constant), or 0 (unused)
  std::vector<InputHold> holds;             ///< holds[input]; empty (or shorter) = linear for the rest

  /// The hold of column `index` (linear when `holds` does not reach it).
  InputHold hold(std::size_t index) const { return index < holds.size() ? holds[index] : InputHold::linear; }

  /// Checks the shape and finds whether the grid is uniform (fast O(1) interval lookup then).
  /// Returns "" or the problem (column size, non-increasing time, non-finite value).
  std::string Finalize();

  bool uniform() const { return uniform_; }
  std::size_t size() const { return time.size(); }
  /// Index of the interval [time[k], time[k+1]) containing t (clamped to [0, size-2]); size >= 2.
  std::size_t interval(double t) const;
  /// Index of the sample whose held value applies at t: the last k with time[k] <= t (0 before the
  /// grid, size-1 from its last sample on); size >= 1.
  std::size_t held_sample(double t) const;

 private:
  bool uniform_ = false;
  double t0_ = 0.0;
  double dt_ = 0.0;
};

template <typename T>
class InputSource {
 public:
  explicit InputSource(const InputTable& table) : table_(&table) {}

  std::size_t size() const { return table_->values.size(); }
  const InputTable& table() const { return *table_; }

  /// The same inputs read by a stage at `stage_time` of the integrator step [step_begin, step_end]
  /// (step_begin < step_end, inside one sample interval): zero-order-held columns are then averaged
  /// over the step as described at the top. A step of zero length gives the plain view.
  InputSource within_step(double step_begin, double step_end, double stage_time) const;

  /// Input `index` (declaration order) at time t, by the column's hold; held outside the grid.
  T operator()(std::size_t index, const T& t) const;

 private:
  T held_average(const std::vector<double>& column, const T& t) const;

  const InputTable* table_;
  bool in_step_ = false;
  double step_begin_ = 0.0;
  double step_end_ = 0.0;
  double stage_time_ = 0.0;
};

// ---------------------------------------------------------------------------------------------
// Implementation
// ---------------------------------------------------------------------------------------------

inline std::string InputTable::Finalize() {
  if (time.empty()) return "input table has no time samples";
  if (values.size() != names.size()) return "input table: " + std::to_string(values.size()) +
                                            " columns for " + std::to_string(names.size()) + " names";
  for (std::size_t k = 0; k < time.size(); ++k) {
    if (!std::isfinite(time[k])) return "input table: time sample " + std::to_string(k + 1) + " (from 1) is not finite";
    if (k > 0 && !(time[k] > time[k - 1]))
      return "input table: time not strictly increasing at sample " + std::to_string(k + 1) + " (from 1)";
  }
  if (holds.size() > values.size()) return "input table: " + std::to_string(holds.size()) +
                                           " holds for " + std::to_string(values.size()) + " columns";
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto& column = values[i];
    if (column.size() > 1 && column.size() != time.size()) {
      return "input table: column '" + names[i] + "' has " + std::to_string(column.size()) + " values for " +
             std::to_string(time.size()) + " time samples";
    }
    for (std::size_t k = 0; k < column.size(); ++k) {
      if (!std::isfinite(column[k]))
        return "input table: column '" + names[i] + "' sample " + std::to_string(k + 1) + " (from 1) is not finite";
    }
  }
  uniform_ = false;
  if (time.size() >= 2) {
    t0_ = time.front();
    dt_ = (time.back() - time.front()) / static_cast<double>(time.size() - 1);
    uniform_ = true;
    for (std::size_t k = 1; k < time.size(); ++k) {
      if (std::abs((time[k] - time[k - 1]) - dt_) > 1e-6 * dt_) {
        uniform_ = false;
        break;
      }
    }
  }
  return "";
}

inline std::size_t InputTable::interval(double t) const {
  assert(time.size() >= 2);
  const std::size_t last = time.size() - 2;
  std::size_t k;
  if (uniform_) {
    const double s = (t - t0_) / dt_;
    k = s <= 0.0 ? 0 : std::min(static_cast<std::size_t>(s), last);
    // Rounding of s near a sample: step to the interval that really contains t.
    while (k > 0 && t < time[k]) --k;
    while (k < last && t >= time[k + 1]) ++k;
  } else {
    const auto it = std::upper_bound(time.begin(), time.end(), t);
    const std::size_t above = static_cast<std::size_t>(it - time.begin());
    k = above == 0 ? 0 : std::min(above - 1, last);
  }
  return k;
}

inline std::size_t InputTable::held_sample(double t) const {
  assert(!time.empty());
  if (time.size() == 1 || t < time[1]) return 0;
  if (t >= time.back()) return time.size() - 1;
  return interval(t);
}

template <typename T>
InputSource<T> InputSource<T>::within_step(double step_begin, double step_end, double stage_time) const {
  InputSource view(*table_);
  if (step_end > step_begin) {
    view.in_step_ = true;
    view.step_begin_ = step_begin;
    view.step_end_ = step_end;
    view.stage_time_ = stage_time;
  }
  return view;
}

template <typename T>
T InputSource<T>::held_average(const std::vector<double>& column, const T& t) const {
  const std::vector<double>& time = table_->time;
  // The read's delay D = stage time - t; the step [a, b] seen through it is [a - D, b - D].
  const T delay = T(stage_time_) - t;
  const T lo = T(step_begin_) - delay;
  const T hi = T(step_end_) - delay;
  std::size_t first = table_->held_sample(scalar_value(lo));
  std::size_t last = table_->held_sample(scalar_value(hi));
  // The upper end sitting exactly on a sample adds nothing of that sample's value.
  if (last > first && time[last] == scalar_value(hi)) --last;
  // For a Jet, a lower end exactly on a sample (D = 0) also takes the zero-width piece of the
  // sample before: its value is 0, its derivative the one for D -> 0+, so a delay fitted from 0
  // has a gradient. Doubles skip it and return the held value bit for bit.
  if constexpr (!std::is_arithmetic_v<T>) {
    if (first > 0 && time[first] == scalar_value(lo)) --first;
  }
  if (first == last) return T(column[first]);
  T integral = T(column[first]) * (T(time[first + 1]) - lo);
  for (std::size_t j = first + 1; j < last; ++j) integral += T(column[j] * (time[j + 1] - time[j]));
  integral += T(column[last]) * (hi - T(time[last]));
  return integral / T(step_end_ - step_begin_);
}

template <typename T>
T InputSource<T>::operator()(std::size_t index, const T& t) const {
  assert(index < table_->values.size());
  const std::vector<double>& column = table_->values[index];
  if (column.empty()) return T(0.0);  // an input the mode does not read (see InputTable)
  if (column.size() == 1 || table_->time.size() == 1) return T(column.front());
  const std::vector<double>& time = table_->time;
  const double ts = scalar_value(t);
  if (table_->hold(index) == InputHold::zero_order) {
    if (in_step_) return held_average(column, t);
    return T(column[table_->held_sample(ts)]);
  }
  if (ts <= time.front()) return T(column.front());
  if (ts >= time.back()) return T(column.back());
  const std::size_t k = table_->interval(ts);
  const double slope = (column[k + 1] - column[k]) / (time[k + 1] - time[k]);
  return T(column[k]) + T(slope) * (t - T(time[k]));
}

}  // namespace hydroid
