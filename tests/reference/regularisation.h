#pragma once
// The reference simulators' own regularisations of non-smooth laws (deliberately other forms and
// widths than hydroid's models/numerics/smooth.h, which the fitted systems use).

#include <algorithm>
#include <cmath>

namespace hydroid::reference {

/// Turbulent orifice law sgn(dp) sqrt(|dp|) with a cubic laminar core of half-width `delta` [Pa]:
///   |dp| >= delta:  sgn(dp) sqrt(|dp|)                       (exact)
///   |dp| <  delta:  sqrt(delta) (5 r - r^3) / 4,  r = dp / delta
/// Value and slope agree at |dp| = delta (C^1), strictly increasing, slope at 0 is 1.25 / sqrt(delta)
/// (hydroid: dp / (dp^2 + dp_t^2)^(1/4), inexact everywhere, error 0.25 (dp_t/dp)^2).
inline double turbulent_root(double dp, double delta) {
  const double a = std::abs(dp);
  if (a >= delta) return std::copysign(std::sqrt(a), dp);
  const double r = dp / delta;
  return std::sqrt(delta) * (5.0 * r - r * r * r) / 4.0;
}

/// d turbulent_root / d dp (> 0 everywhere).
inline double turbulent_root_slope(double dp, double delta) {
  const double a = std::abs(dp);
  if (a >= delta) return 0.5 / std::sqrt(a);
  const double r = dp / delta;
  return (5.0 - 3.0 * r * r) / (4.0 * std::sqrt(delta));
}

/// Sign of a velocity for friction: tanh(v / width) (hydroid: v / sqrt(v^2 + eps^2)).
/// Error |tanh - sign| < 2 exp(-2 |v| / width): below 1e-8 for |v| > 10 width.
inline double friction_sign(double v, double width) { return std::tanh(v / width); }

/// Linear ramp from 0 (d <= 0) to 1 (d >= width): the reference's hard-ish end-stop gate
/// (continuous, slope 1/width inside; hydroid's gate is a C^1 cubic over a 10x wider band).
inline double linear_gate(double d, double width) { return std::clamp(d / width, 0.0, 1.0); }

}  // namespace hydroid::reference
