#pragma once
// Monotone look-up table "relative opening over spool position" of a proportional valve
// (report §"Relative Opening", look-up tables lookupopenPA/PB/AT/BT over lookupspoolPA/...).
//
// Interpolation: monotone piecewise-cubic Hermite (Fritsch–Carlson 1980, with the Fritsch–Butland
// weighted-harmonic-mean tangents that MATLAB's pchip uses):
//
//   d_k = (y_{k+1} - y_k) / h_k,  h_k = x_{k+1} - x_k                       secants
//   m_k = 0                                          if d_{k-1} d_k <= 0     (flat or extremum)
//   m_k = 3 (h_{k-1} + h_k) / ((2h_k + h_{k-1})/d_{k-1} + (h_k + 2h_{k-1})/d_k)   otherwise (interior)
//   m_0 = d_0,  m_{n-1} = d_{n-2}                                          end tangents
//   y(x) = h00(t) y_k + h10(t) h_k m_k + h01(t) y_{k+1} + h11(t) h_k m_{k+1},  t = (x - x_k)/h_k
//
// Properties (tested): passes through every point; monotone between points (the harmonic mean keeps
// 0 <= m_k <= 3 min(d_{k-1}, d_k), inside the Fritsch–Carlson region), so no overshoot below the
// leakage floor or above 1; flat segments (equal breakpoint values) stay exactly flat; C^1 in x, so a
// ceres::Jet spool position has a continuous derivative everywhere (only the second derivative jumps at
// the knots). Outside [x_0, x_{n-1}] the table is extended linearly with the end tangent (C^1; values
// there are not physical, the spool is limited to |x| <= 1 upstream).
//
// Why not piecewise-linear (the report's Simulink default): its slope jumps at the knots, and a fit's
// Gauss-Newton step across a knot then sees a Jacobian that changes abruptly (STYLE §6).
//
// Branches are on the spool position (a state) only, to find the interval; value and slope agree at
// every switch.

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hydroid {

// ----------------------------------------------------------------------------------------------
// Declarations
// ----------------------------------------------------------------------------------------------

class OpeningTable {
 public:
  OpeningTable() = default;
  /// spool: strictly increasing breakpoints [-] (normalised spool position); opening: values [-] at
  /// those points, monotone (non-decreasing or non-increasing), finite. Throws std::invalid_argument
  /// naming `name` and the offending index otherwise.
  OpeningTable(std::string name, std::vector<double> spool, std::vector<double> opening);

  /// Smooth (C^1) monotone interpolation at spool position x (double or ceres::Jet).
  template <typename T>
  T operator()(const T& x) const;

  const std::string& name() const { return name_; }
  const std::vector<double>& spool() const { return spool_; }
  const std::vector<double>& opening() const { return opening_; }
  const std::vector<double>& tangents() const { return tangent_; }
  double min_opening() const;
  double max_opening() const;

 private:
  std::string name_;
  std::vector<double> spool_;
  std::vector<double> opening_;
  std::vector<double> tangent_;
};

// ----------------------------------------------------------------------------------------------
// Implementation
// ----------------------------------------------------------------------------------------------

inline OpeningTable::OpeningTable(std::string name, std::vector<double> spool, std::vector<double> opening)
    : name_(std::move(name)), spool_(std::move(spool)), opening_(std::move(opening)) {
  const std::size_t n = spool_.size();
  const std::string where = "opening table '" + name_ + "': ";
  if (n < 2) throw std::invalid_argument(where + "expected at least 2 breakpoints, got " + std::to_string(n));
  if (opening_.size() != n) {
    throw std::invalid_argument(where + "expected as many openings as spool breakpoints (" + std::to_string(n) +
                                "), got " + std::to_string(opening_.size()));
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(spool_[k]) || !std::isfinite(opening_[k])) {
      throw std::invalid_argument(where + "entry " + std::to_string(k) + " is not a finite number");
    }
    if (k > 0 && !(spool_[k] > spool_[k - 1])) {
      throw std::invalid_argument(where + "spool breakpoints must be strictly increasing, but entry " +
                                  std::to_string(k) + " (" + std::to_string(spool_[k]) + ") <= entry " +
                                  std::to_string(k - 1) + " (" + std::to_string(spool_[k - 1]) + ")");
    }
  }
  bool rising = false, falling = false;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    if (opening_[k + 1] > opening_[k]) rising = true;
    if (opening_[k + 1] < opening_[k]) falling = true;
    if (rising && falling) {
      throw std::invalid_argument(where + "openings must be monotone (all non-decreasing or all non-increasing); "
                                  "the direction changes at entry " + std::to_string(k + 1));
    }
  }
  std::vector<double> h(n - 1), d(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    h[k] = spool_[k + 1] - spool_[k];
    d[k] = (opening_[k + 1] - opening_[k]) / h[k];
  }
  tangent_.assign(n, 0.0);
  tangent_[0] = d[0];
  tangent_[n - 1] = d[n - 2];
  for (std::size_t k = 1; k + 1 < n; ++k) {
    if (d[k - 1] * d[k] > 0.0) {
      tangent_[k] = 3.0 * (h[k - 1] + h[k]) / ((2.0 * h[k] + h[k - 1]) / d[k - 1] + (h[k] + 2.0 * h[k - 1]) / d[k]);
    }
  }
}

inline double OpeningTable::min_opening() const {
  double m = opening_.front();
  for (double y : opening_) m = y < m ? y : m;
  return m;
}

inline double OpeningTable::max_opening() const {
  double m = opening_.front();
  for (double y : opening_) m = y > m ? y : m;
  return m;
}

template <typename T>
T OpeningTable::operator()(const T& x) const {
  const std::size_t n = spool_.size();
  if (x <= T(spool_.front())) return T(opening_.front()) + T(tangent_.front()) * (x - T(spool_.front()));
  if (x >= T(spool_.back())) return T(opening_.back()) + T(tangent_.back()) * (x - T(spool_.back()));
  std::size_t lo = 0, hi = n - 1;  // spool_[lo] < x < spool_[hi]
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    if (x < T(spool_[mid])) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  const double hk = spool_[hi] - spool_[lo];
  const T t = (x - T(spool_[lo])) / T(hk);
  const T t2 = t * t;
  const T t3 = t2 * t;
  const T h00 = T(2.0) * t3 - T(3.0) * t2 + T(1.0);
  const T h10 = t3 - T(2.0) * t2 + t;
  const T h01 = T(-2.0) * t3 + T(3.0) * t2;
  const T h11 = t3 - t2;
  return h00 * T(opening_[lo]) + h10 * T(hk * tangent_[lo]) + h01 * T(opening_[hi]) + h11 * T(hk * tangent_[hi]);
}

}  // namespace hydroid
