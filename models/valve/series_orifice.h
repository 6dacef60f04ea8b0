#pragma once
// Two turbulent orifices in series with no volume between them act as one orifice (used by the
// servovalve's valve-body and manifold losses, paper eqs. (14)-(15), and by the boom's hose losses).
//
// Claim: orifices K1 and K2 carrying the same flow q are one turbulent orifice
//   Ks = (1/K1^2 + 1/K2^2)^(-1/2) = K1 K2 / sqrt(K1^2 + K2^2)   (the second form is finite as K1 -> 0).
// Proof: each law reads dp_i = q |q| / K_i^2 (the inverse of q = K_i phi(dp_i), phi(dp) |phi(dp)| = dp).
// The drops add: dp = q |q| (1/K1^2 + 1/K2^2). q -> q|q| is strictly increasing and onto, so
// q = phi(dp) / sqrt(1/K1^2 + 1/K2^2) is the unique solution.
//
// A regularised phi (signed_sqrt, laminar below dp_t) is applied once to the whole series path, so the
// identity is exact for |dp| >> dp_t.

#include <cmath>

namespace hydroid {

/// Ks = K1 K2 / sqrt(K1^2 + K2^2) [m^3/(s Pa^0.5)]. K1, K2 >= 0, not both 0.
template <typename T>
T series_coefficient(const T& K1, const T& K2) {
  using std::sqrt;
  return K1 * K2 / sqrt(K1 * K1 + K2 * K2);
}

/// Pressure drop q|q| / K^2 [Pa] across a turbulent orifice K carrying q (C^1 at q = 0).
template <typename T>
T orifice_pressure_drop(const T& q, const T& K) {
  using std::abs;
  return q * abs(q) / (K * K);
}

}  // namespace hydroid
