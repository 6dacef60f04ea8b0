#pragma once
// A complex number as an explicit (real, imaginary) pair of a scalar T, for frequency responses
// that must be differentiated by Ceres. std::complex<ceres::Jet> is not used: the standard only
// specifies std::complex for float, double and long double, and its division and abs go through
// library code (scaling, branches on magnitudes, hypot) that is not Jet-safe. Here every operation
// is plain +, -, *, / on T, plus sin/cos for e^{j·phi}; nothing branches on a value.

#include <cmath>

namespace hydroid::linear {

template <typename T>
struct ComplexPair {
  T re;  ///< real part
  T im;  ///< imaginary part

  ComplexPair() : re(T(0)), im(T(0)) {}
  ComplexPair(const T& real, const T& imag) : re(real), im(imag) {}
  explicit ComplexPair(const T& real) : re(real), im(T(0)) {}
};

template <typename T>
ComplexPair<T> operator+(const ComplexPair<T>& a, const ComplexPair<T>& b) {
  return {a.re + b.re, a.im + b.im};
}
template <typename T>
ComplexPair<T> operator-(const ComplexPair<T>& a, const ComplexPair<T>& b) {
  return {a.re - b.re, a.im - b.im};
}
template <typename T>
ComplexPair<T> operator-(const ComplexPair<T>& a) {
  return {-a.re, -a.im};
}
template <typename T>
ComplexPair<T> operator*(const ComplexPair<T>& a, const ComplexPair<T>& b) {
  return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
}
template <typename T>
ComplexPair<T> operator*(const T& k, const ComplexPair<T>& a) {
  return {k * a.re, k * a.im};
}
/// Division by the squared modulus; the caller guarantees b != 0 (a transfer function's
/// denominator evaluated on the jw axis of a stable, non-degenerate model).
template <typename T>
ComplexPair<T> operator/(const ComplexPair<T>& a, const ComplexPair<T>& b) {
  const T d = b.re * b.re + b.im * b.im;
  return {(a.re * b.re + a.im * b.im) / d, (a.im * b.re - a.re * b.im) / d};
}

/// |z|^2 (no square root, so it stays differentiable at z = 0).
template <typename T>
T norm2(const ComplexPair<T>& z) {
  return z.re * z.re + z.im * z.im;
}

/// e^{j·phi}.
template <typename T>
ComplexPair<T> unit_phasor(const T& phi) {
  using std::cos;
  using std::sin;
  return {cos(phi), sin(phi)};
}

/// s = jw on the imaginary axis.
template <typename T>
ComplexPair<T> jw(const T& w) {
  return {T(0), w};
}

}  // namespace hydroid::linear
