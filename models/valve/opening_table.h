#pragma once
// Monotone look-up table "relative opening over spool position" of a proportional valve
// (report §"Relative Opening", look-up tables lookupopenPA/PB/AT/BT over lookupspoolPA/...), with
// two interpolations between the points (OpeningInterpolation; a structural choice of the system
// that uses the table, e.g. the boom's "opening_interpolation"):
//
// monotone_cubic (default): monotone piecewise-cubic Hermite (Fritsch–Carlson 1980, with the
// Fritsch–Butland weighted-harmonic-mean tangents that MATLAB's pchip uses):
//
//   d_k = (y_{k+1} - y_k) / h_k,  h_k = x_{k+1} - x_k                       secants
//   m_k = 0                                          if d_{k-1} d_k <= 0     (flat or extremum)
//   m_k = 3 (h_{k-1} + h_k) / ((2h_k + h_{k-1})/d_{k-1} + (h_k + 2h_{k-1})/d_k)   otherwise (interior)
//   m_0 = d_0,  m_{n-1} = d_{n-2}                                          end tangents
//   y(x) = h00(t) y_k + h10(t) h_k m_k + h01(t) y_{k+1} + h11(t) h_k m_{k+1},  t = (x - x_k)/h_k
//
//   Properties (tested): passes through every point; monotone between points (the harmonic mean keeps
//   0 <= m_k <= 3 min(d_{k-1}, d_k), inside the Fritsch–Carlson region), so no overshoot below the
//   leakage floor or above 1; flat segments (equal breakpoint values) stay exactly flat; C^1 in x.
//
// linear: straight lines between the points, as a Simulink 1-D Lookup Table interpolates by default
// (the report's model), with the slope jump at every interior knot x_k regularised (STYLE §6) by a
// quadratic blend over |x - x_k| <= w_k, w_k = kLinearBlendFraction · min(h_{k-1}, h_k):
//
//   y(x) = y_k + d_{k-1} s + (d_k - d_{k-1}) (s + w_k)^2 / (4 w_k),   s = x - x_k in [-w_k, w_k]
//
//   (the piecewise-linear curve averaged over a window of width 2 w_k). Value and slope join both
//   lines at s = +-w_k; the slope moves linearly from d_{k-1} to d_k, so the curve is C^1 and stays
//   monotone. Outside the blends (in particular at every interval midpoint) it IS the straight line;
//   inside, it lies on the convex side of the corner by (d_k - d_{k-1}) w_k / 4 at most, reached at
//   the knot itself: y(x_k) = y_k + (d_k - d_{k-1}) w_k / 4. For the report's tables (fraction 0.01)
//   that is at most 2.7e-4 (PA at x = 0.5: d 0.60 -> 1.68 over w = 1e-3; 0.2 % of the opening there).
//
//   Where a flat segment (the leakage floor, d = 0) meets a sloped one, the blend lies on the sloped
//   side only, so the flat stays exactly flat (a symmetric blend would lift the null leakage of the P
//   paths by 8.4e-5, 14 %, and that is the effect the null-leakage candidate estimates): over
//   t = |x - x_k| / (2 w_k) in [0, 1] on the sloped side, the cubic Hermite from the flat's value and
//   slope 0 to the line's value and slope d,
//
//     y = y_k + 2 d w_k (2 t^2 - t^3) sign(x - x_k),   slope d t (4 - 3 t)  (monotone, C^1),
//
//   which is off the line by 2 |d| w_k t (1 - t)^2 <= 8 |d| w_k / 27 (at t = 1/3), towards the
//   flat's value (never beyond it). For the report's tables 1.8e-4 (PA at x = 0: d 0.16, w 2e-3).
//
// Both: outside [x_0, x_{n-1}] the table is extended linearly with the end slope (Simulink's default
// "linear" extrapolation; C^1; values there are not physical, the spool is limited to |x| <= 1
// upstream). A ceres::Jet spool position has a continuous derivative everywhere.
//
// Branches are on the spool position (a state) only, to find the interval or blend; value and slope
// agree at every switch.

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

/// How an opening table interpolates between its points (see the header comment).
enum class OpeningInterpolation { monotone_cubic, linear };

/// Half-width of the linear table's blend at a knot, as a share of the shorter neighbouring
/// interval [-]: small enough that the value error (d_k - d_{k-1}) w_k / 4 stays below the report
/// tables' leakage openings' scatter, large enough that the blend is a resolvable curve.
inline constexpr double kLinearBlendFraction = 0.01;

/// "monotone_cubic" / "linear" (the spelling configurations use).
inline const char* opening_interpolation_name(OpeningInterpolation interpolation);
/// The interpolation with this spelling; throws std::out_of_range naming the choices otherwise.
inline OpeningInterpolation opening_interpolation_from_name(const std::string& name);

class OpeningTable {
 public:
  OpeningTable() = default;
  /// spool: strictly increasing breakpoints [-] (normalised spool position); opening: values [-] at
  /// those points, monotone (non-decreasing or non-increasing), finite. Throws std::invalid_argument
  /// naming `name` and the offending index otherwise.
  OpeningTable(std::string name, std::vector<double> spool, std::vector<double> opening,
               OpeningInterpolation interpolation = OpeningInterpolation::monotone_cubic);

  /// Smooth (C^1) monotone interpolation at spool position x (double or ceres::Jet).
  template <typename T>
  T operator()(const T& x) const;

  const std::string& name() const { return name_; }
  OpeningInterpolation interpolation() const { return interpolation_; }
  const std::vector<double>& spool() const { return spool_; }
  const std::vector<double>& opening() const { return opening_; }
  /// Slope at every point: the cubic's tangents m_k; for linear, the slope of the line leaving the
  /// point (d_k; the last point: d_{n-2}).
  const std::vector<double>& tangents() const { return tangent_; }
  /// linear: how far below / above each point its blend reaches (w_k both for a corner of two
  /// sloped or two flat lines, 0 and 2 w_k next to a flat, 0 at the two end points); cubic: all 0.
  const std::vector<double>& blend_before() const { return blend_before_; }
  const std::vector<double>& blend_after() const { return blend_after_; }
  double min_opening() const;
  double max_opening() const;

 private:
  template <typename T>
  T cubic(const T& x, std::size_t lo, std::size_t hi) const;
  template <typename T>
  T linear(const T& x, std::size_t lo, std::size_t hi) const;

  std::string name_;
  OpeningInterpolation interpolation_ = OpeningInterpolation::monotone_cubic;
  std::vector<double> spool_;
  std::vector<double> opening_;
  std::vector<double> tangent_;
  std::vector<double> blend_before_, blend_after_;
};

// ----------------------------------------------------------------------------------------------
// Implementation
// ----------------------------------------------------------------------------------------------

inline const char* opening_interpolation_name(OpeningInterpolation interpolation) {
  return interpolation == OpeningInterpolation::linear ? "linear" : "monotone_cubic";
}

inline OpeningInterpolation opening_interpolation_from_name(const std::string& name) {
  if (name == "monotone_cubic") return OpeningInterpolation::monotone_cubic;
  if (name == "linear") return OpeningInterpolation::linear;
  throw std::out_of_range("unknown opening interpolation '" + name + "'; expected monotone_cubic or linear");
}

inline OpeningTable::OpeningTable(std::string name, std::vector<double> spool, std::vector<double> opening,
                                  OpeningInterpolation interpolation)
    : name_(std::move(name)), interpolation_(interpolation), spool_(std::move(spool)), opening_(std::move(opening)) {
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
  blend_before_.assign(n, 0.0);
  blend_after_.assign(n, 0.0);
  tangent_[0] = d[0];
  tangent_[n - 1] = d[n - 2];
  for (std::size_t k = 1; k + 1 < n; ++k) {
    if (interpolation_ == OpeningInterpolation::linear) {
      tangent_[k] = d[k];
      const double w = kLinearBlendFraction * (h[k - 1] < h[k] ? h[k - 1] : h[k]);
      const bool flat_before = d[k - 1] == 0.0, flat_after = d[k] == 0.0;
      blend_before_[k] = flat_before == flat_after ? w : (flat_before ? 0.0 : 2.0 * w);
      blend_after_[k] = flat_before == flat_after ? w : (flat_after ? 0.0 : 2.0 * w);
    } else if (d[k - 1] * d[k] > 0.0) {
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
  return interpolation_ == OpeningInterpolation::linear ? linear(x, lo, hi) : cubic(x, lo, hi);
}

template <typename T>
T OpeningTable::cubic(const T& x, std::size_t lo, std::size_t hi) const {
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

template <typename T>
T OpeningTable::linear(const T& x, std::size_t lo, std::size_t hi) const {
  // spool_[lo] <= x < spool_[hi]: the line of interval lo, or the blend of the knot whose reach x
  // is within (blends of neighbouring knots never overlap: their reaches sum to <= 0.04 h_lo).
  auto blend = [&](std::size_t k) {
    const double before = tangent_[k - 1], after = tangent_[k];
    const T s = x - T(spool_[k]);
    if (blend_before_[k] == blend_after_[k]) {  // two sloped (or two flat) lines: symmetric quadratic
      const double w = blend_before_[k];
      const T r = s + T(w);
      return T(opening_[k]) + T(before) * s + T((after - before) / (4.0 * w)) * r * r;
    }
    // Next to a flat: the cubic on the sloped side, t = |s| / (2 w) = |s| / reach.
    const double reach = blend_before_[k] > 0.0 ? blend_before_[k] : blend_after_[k];
    const double slope = blend_before_[k] > 0.0 ? before : after;
    const T t = (blend_before_[k] > 0.0 ? -s : s) / T(reach);
    const T shape = t * t * (T(2.0) - t);
    return T(opening_[k]) + T(blend_before_[k] > 0.0 ? -slope * reach : slope * reach) * shape;
  };
  if (blend_after_[lo] > 0.0 && x - T(spool_[lo]) < T(blend_after_[lo])) return blend(lo);
  if (blend_before_[hi] > 0.0 && T(spool_[hi]) - x < T(blend_before_[hi])) return blend(hi);
  return T(opening_[lo]) + T(tangent_[lo]) * (x - T(spool_[lo]));
}

}  // namespace hydroid
