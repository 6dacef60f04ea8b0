#pragma once
// The input signals of a simulation, readable at any time by a system.
//
// InputTable holds sampled input signals (double, SI) on one time grid, one column per declared
// input in declaration order. A column is either one value per time sample, or a single value (a
// constant input, e.g. a regulated supply pressure), or empty (an input the chosen mode does not
// read; reading it is a programmer error and returns 0).
//
// InputSource<T> is the view a system's templated members receive. inputs(i, t) interpolates
// column i LINEARLY between samples and holds the first/last value outside the grid. t is a T, so
// a transport delay D that is a fitted parameter gets its derivative: inputs(i, t - D) has
// d/dD = -(slope of the segment), exact for the piecewise-linear input (the derivative jumps at the
// samples, where the one-sided slope of the segment containing t is used).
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

  /// Checks the shape and finds whether the grid is uniform (fast O(1) interval lookup then).
  /// Returns "" or the problem (column size, non-increasing time, non-finite value).
  std::string Finalize();

  bool uniform() const { return uniform_; }
  std::size_t size() const { return time.size(); }
  /// Index of the interval [time[k], time[k+1]] containing t (clamped to [0, size-2]); size >= 2.
  std::size_t interval(double t) const;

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

  /// Input `index` (declaration order) at time t: linear interpolation, held outside the grid.
  T operator()(std::size_t index, const T& t) const;

 private:
  const InputTable* table_;
};

// ---------------------------------------------------------------------------------------------
// Implementation
// ---------------------------------------------------------------------------------------------

inline std::string InputTable::Finalize() {
  if (time.empty()) return "input table has no time samples";
  if (values.size() != names.size()) return "input table: " + std::to_string(values.size()) +
                                            " columns for " + std::to_string(names.size()) + " names";
  for (std::size_t k = 0; k < time.size(); ++k) {
    if (!std::isfinite(time[k])) return "input table: time sample " + std::to_string(k) + " is not finite";
    if (k > 0 && !(time[k] > time[k - 1]))
      return "input table: time not strictly increasing at sample " + std::to_string(k);
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto& column = values[i];
    if (column.size() > 1 && column.size() != time.size()) {
      return "input table: column '" + names[i] + "' has " + std::to_string(column.size()) + " values for " +
             std::to_string(time.size()) + " time samples";
    }
    for (std::size_t k = 0; k < column.size(); ++k) {
      if (!std::isfinite(column[k]))
        return "input table: column '" + names[i] + "' sample " + std::to_string(k) + " is not finite";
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

template <typename T>
T InputSource<T>::operator()(std::size_t index, const T& t) const {
  assert(index < table_->values.size());
  const std::vector<double>& column = table_->values[index];
  if (column.empty()) return T(0.0);  // an input the mode does not read (see InputTable)
  if (column.size() == 1 || table_->time.size() == 1) return T(column.front());
  const std::vector<double>& time = table_->time;
  const double ts = scalar_value(t);
  if (ts <= time.front()) return T(column.front());
  if (ts >= time.back()) return T(column.back());
  const std::size_t k = table_->interval(ts);
  const double slope = (column[k + 1] - column[k]) / (time[k + 1] - time[k]);
  return T(column[k]) + T(slope) * (t - T(time[k]));
}

}  // namespace hydroid
