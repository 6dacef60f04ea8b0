#pragma once
// Reduced valve-stage lags, for a frequency test whose band ends below the corner of the paper's
// second-order spool model V(s), eq. (17). There the band constrains only what the response does
// up to its top frequency: a single lag, or two real poles, and a static gain.
//
//   first order + delay:    Vf(s) = K e^{-sD} / (1 + s/p)
//   real-pole pair (+ D):   Vr(s) = K e^{-sD} / ((1 + s/p1)(1 + s/p2))
//   second order, gain K:   K V(s), V of eq. (17)
//
// Vr equals eq. (17) with wnv = sqrt(p1 p2) and zeta_v = (p1 + p2) / (2 sqrt(p1 p2)) >= 1
// (real_pair_natural_frequency / real_pair_damping_ratio below), so a real-pole answer can stand in
// for V(s) where a later stage reads wnv, zeta_v and D. K is the static gain x/u (eq. 17 fixes it
// at 1; a measured stage whose command and spool scales differ has K != 1).
//
// Everything is templated on the scalar T (double or ceres::Jet).

#include <cmath>

#include "models/core/parameter_info.h"
#include "models/linear/complex_pair.h"

namespace hydroid::linear {

/// Name, unit, domain of the reduced models' parameters (the delay is valve.delay of
/// kValveDynamicsTable).
inline constexpr ParameterInfo kValveLagTable[] = {
    {"valve.dc_gain", "K", "-", 1.0, 1e-3, 1e3, 1.0, "eq. (17) has K = 1; free with \"dc_gain\": \"free\"",
     "static gain x/u of the valve stage"},
    {"valve.pole", "p", "rad/s", 2.0 * 3.141592653589793 * 50.0, 1e-2, 1e7, 500.0, "first-order lag, assumed",
     "pole (corner frequency) of the first-order valve lag"},
    {"valve.pole_1", "p1", "rad/s", 2.0 * 3.141592653589793 * 10.0, 1e-2, 1e7, 500.0, "real-pole pair, assumed",
     "lower pole of the real-pole-pair valve lag"},
    {"valve.pole_2", "p2", "rad/s", 2.0 * 3.141592653589793 * 50.0, 1e-2, 1e7, 500.0, "real-pole pair, assumed",
     "upper pole of the real-pole-pair valve lag"},
};

/// Vf(jw) / K = e^{-jwD} / (1 + jw/p).
template <typename T>
ComplexPair<T> first_order_lag_response(const T& w, const T& pole, const T& delay);

/// Vr(jw) / K = e^{-jwD} / ((1 + jw/p1)(1 + jw/p2)).
template <typename T>
ComplexPair<T> real_pole_pair_response(const T& w, const T& pole_1, const T& pole_2, const T& delay);

/// wnv = sqrt(p1 p2) of the eq. (17) form of Vr.
template <typename T>
T real_pair_natural_frequency(const T& pole_1, const T& pole_2);

/// zeta_v = (p1 + p2) / (2 sqrt(p1 p2)) of the eq. (17) form of Vr.
template <typename T>
T real_pair_damping_ratio(const T& pole_1, const T& pole_2);

// ---------------------------------------------------------------------------------------------
// Implementation
// ---------------------------------------------------------------------------------------------

template <typename T>
ComplexPair<T> first_order_lag_response(const T& w, const T& pole, const T& delay) {
  return unit_phasor(T(-(w * delay))) / ComplexPair<T>(T(1), w / pole);
}

template <typename T>
ComplexPair<T> real_pole_pair_response(const T& w, const T& pole_1, const T& pole_2, const T& delay) {
  return unit_phasor(T(-(w * delay))) / (ComplexPair<T>(T(1), w / pole_1) * ComplexPair<T>(T(1), w / pole_2));
}

template <typename T>
T real_pair_natural_frequency(const T& pole_1, const T& pole_2) {
  using std::sqrt;
  return sqrt(pole_1 * pole_2);
}

template <typename T>
T real_pair_damping_ratio(const T& pole_1, const T& pole_2) {
  using std::sqrt;
  return (pole_1 + pole_2) / (T(2) * sqrt(pole_1 * pole_2));
}

}  // namespace hydroid::linear
