#pragma once
// Smooth replacements for the non-smooth laws of hydraulics, so Jacobians exist everywhere
// (STYLE §6). Each works for double and ceres::Jet; each states its deviation from the exact law.

#include <cmath>

namespace hydroid {

/// sign(x) ~ x / sqrt(x^2 + eps^2). Error |s - sign(x)| < 0.5 eps^2/x^2 for |x| >> eps; s(0) = 0.
template <typename T>
T smooth_sign(const T& x, double eps) {
  using std::sqrt;
  return x / sqrt(x * x + T(eps * eps));
}

/// Signed square root sgn(dp)·sqrt(|dp|) (paper eq. 3), regularised: dp / (dp^2 + dp_t^2)^(1/4).
/// Laminar (linear, slope 1/sqrt(dp_t)) for |dp| << dp_t, turbulent for |dp| >> dp_t, with
/// relative error < 0.25 (dp_t/dp)^2 there. dp_t is the laminar transition pressure [Pa].
template <typename T>
T signed_sqrt(const T& dp, double transition_pressure) {
  using std::sqrt;
  return dp / sqrt(sqrt(dp * dp + T(transition_pressure * transition_pressure)));
}

/// max(x, 0) ~ (x + sqrt(x^2 + eps^2)) / 2; error <= eps/2 (at x = 0), < eps^2/(4|x|) away from it.
/// For x < 0 evaluated as eps^2 / (2 (sqrt(x^2 + eps^2) - x)), the same value without the
/// cancellation of x + sqrt(x^2 + eps^2) (which left ~1e-16 |x| of rounding, times an end stop's
/// 1e9 N/m a force noise that finite-difference checks of the boom saw).
template <typename T>
T smooth_positive(const T& x, double eps) {
  using std::sqrt;
  const T root = sqrt(x * x + T(eps * eps));
  if (x < T(0.0)) return T(0.5 * eps * eps) / (root - x);
  return T(0.5) * (x + root);
}

/// |x| ~ sqrt(x^2 + eps^2); error <= eps.
template <typename T>
T smooth_abs(const T& x, double eps) {
  using std::sqrt;
  return sqrt(x * x + T(eps * eps));
}

/// Clamp to [lo, hi] with smooth corners of width eps (error <= eps/2 at the corners).
template <typename T>
T smooth_clamp(const T& x, double lo, double hi, double eps) {
  const T above_lo = T(lo) + smooth_positive(T(x - T(lo)), eps);
  return T(hi) - smooth_positive(T(T(hi) - above_lo), eps);
}

}  // namespace hydroid
