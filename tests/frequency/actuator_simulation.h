#pragma once
// Test support for tests/frequency: the LINEAR actuator of the paper's Appendix as a state-space
// model built from the component equations (A1)-(A3), (A5), (A20)-(A21), (A25) and (16)-(17) —
// not from the transfer functions (A27)-(A32) under test — simulated in the time domain by exact
// discretisation, plus a seeded pink-noise generator.
//
// State s = [x, x', ym, yp, yt, yt', dp] (spool, spool rate, mount deflection, pushrod deflection,
// table position, table velocity, p1 - p2):
//   x''  = wnv^2 (u(t - D) - x) - 2 zeta_v wnv x'                     (17)
//   Cm ym' = -A dp - Km ym                                            (A2), massless cylinder body
//   Cp yp' = -A dp - Kp yp                                            (A3), massless piston
//   Mt yt'' = A dp                                                    (A1), f = fh = A dp (6)
//   V/(2B) dp' = Kv sqrt((Ps-Pr)/2) x - A yc' - (Cl + Cb/(2 sqrt(dP))) dp   (A20), (A21), (A25)
//   yc = yt - ym - yp                                                 (A5)
//   ya = yt - yp                                                      (A4); ÿa from s' (no feedthrough)
//
// Time stepping: the input is held over each fine step h at its value at the step's midpoint
// (u is generated on a grid of h/2), and the step is the exact matrix exponential of the held
// input. The equivalent filter is a rectangle centred on the step: zero phase, magnitude
// sinc(w h/2), i.e. a relative error below (w h)^2/24 = 6e-5 at 200 Hz for h = 1/32768 s. The
// delay D must be a whole number of half steps. The result therefore matches the continuous
// transfer functions, not a ZOH-discretised one.

#include <unsupported/Eigen/FFT>
#include <unsupported/Eigen/MatrixFunctions>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>
#include <vector>

#include "models/linear/actuator_appendix.h"

namespace hydroid::testing {

struct ActuatorTruth {
  linear::ValveDynamicsParams<double> valve;
  linear::MechanicalParams<double> mechanics;
  linear::HydraulicParams<double> hydraulics;
};

/// Truth used by the recovery tests, in the range of the paper's Table 2 (values not in Table 2
/// are assumptions, see models/linear/actuator_appendix.h): Mt = 23 t / 4 per actuator (assumed
/// share), A = 127 cm^2, V = 700 cm^3, Cl = 11.9e-12, Ps = 275 bar, Pr = 5 bar, dP = 70 bar.
/// Cm/Km = Cp/Kp (A12) holds, so the appendix's linear model is exact for this truth.
inline ActuatorTruth table2_truth() {
  ActuatorTruth t;
  t.valve = {2.0 * M_PI * 90.0, 0.7, 131.0 / 65536.0};  // D ≈ 2 ms, a whole number of h/2 at 32768 Hz
  const double tau = 3.4e5 / 2.0e9;                     // t = Cp/Kp (A12)
  t.mechanics = {23000.0 / 4.0, 1.0e9, tau * 1.0e9, 2.0e9, 3.4e5};
  t.hydraulics = {127e-4, 700e-6, 1.4e9, 11.9e-12, 2.5e-7, 70e5, 1.73e-6, 275e5, 5e5};
  return t;
}

struct StateSpace {
  Eigen::Matrix<double, 7, 7> a;
  Eigen::Matrix<double, 7, 1> b;  ///< input u(t - D)
};

inline StateSpace actuator_state_space(const ActuatorTruth& t) {
  const auto& v = t.valve;
  const auto& m = t.mechanics;
  const auto& h = t.hydraulics;
  StateSpace ss;
  ss.a.setZero();
  ss.b.setZero();
  const double wn = v.natural_frequency, z = v.damping_ratio;
  ss.a(0, 1) = 1.0;
  ss.a(1, 0) = -wn * wn;
  ss.a(1, 1) = -2.0 * z * wn;
  ss.b(1) = wn * wn;
  // ym' and yp' rows
  ss.a(2, 6) = -h.piston_area / m.mount_damping;
  ss.a(2, 2) = -m.mount_stiffness / m.mount_damping;
  ss.a(3, 6) = -h.piston_area / m.pushrod_damping;
  ss.a(3, 3) = -m.pushrod_stiffness / m.pushrod_damping;
  ss.a(4, 5) = 1.0;
  ss.a(5, 6) = h.piston_area / m.table_mass;
  // dp' = 2B/V (Kq x - A (yt' - ym' - yp') - CL dp)
  const double kq = h.flow_coefficient * std::sqrt((h.supply_pressure - h.return_pressure) / 2.0);
  const double cl = h.leakage + h.bleed / (2.0 * std::sqrt(h.nominal_pressure));
  const double k = 2.0 * h.bulk_modulus / h.half_volume;
  Eigen::Matrix<double, 1, 7> ycdot = ss.a.row(4) - ss.a.row(2) - ss.a.row(3);
  ss.a.row(6) = -k * h.piston_area * ycdot;
  ss.a(6, 0) += k * kq;
  ss.a(6, 6) += -k * cl;
  return ss;
}

/// Output rows: yc = C_yc s;  ÿa = C_acc s' (s' without the input term, which only enters x'').
inline Eigen::Matrix<double, 1, 7> yc_row() {
  Eigen::Matrix<double, 1, 7> c = Eigen::Matrix<double, 1, 7>::Zero();
  c(4) = 1.0;
  c(2) = -1.0;
  c(3) = -1.0;
  return c;
}
inline Eigen::Matrix<double, 1, 7> accel_row(const ActuatorTruth& t) {
  // ya = yt - yp: ÿa = yt'' - yp'' with yp'' = row3 · s'
  const StateSpace ss = actuator_state_space(t);
  Eigen::Matrix<double, 1, 7> c = ss.a.row(5) - ss.a.row(3) * ss.a;
  return c;
}

/// Frequency responses of the state-space model at w [rad/s]: x/u, yc/u, ÿa/u (delay included).
struct StateSpaceResponse {
  std::complex<double> x, yc, accel;
};
inline StateSpaceResponse state_space_response(const ActuatorTruth& t, double w) {
  const StateSpace ss = actuator_state_space(t);
  using C = std::complex<double>;
  const Eigen::Matrix<C, 7, 7> m = C(0.0, w) * Eigen::Matrix<C, 7, 7>::Identity() - ss.a.cast<C>();
  // Partial pivoting: no rank decision (full pivoting wrongly declares this badly scaled,
  // 1e-8 .. 1e14, matrix singular).
  const Eigen::Matrix<C, 7, 1> s = m.partialPivLu().solve(ss.b.cast<C>()) * std::polar(1.0, -w * t.valve.delay);
  const Eigen::Matrix<C, 1, 7> acc = (ss.a.row(5) - ss.a.row(3) * ss.a).cast<C>();
  return {s(0), (yc_row().cast<C>() * s)(0), (acc * s)(0)};
}

/// Band-limited pink noise: amplitude spectrum ∝ 1/sqrt(f) on [f_low, f_high], zero elsewhere,
/// uniformly random phases from a seeded mt19937_64, by one inverse FFT; scaled to `rms`.
/// n must be even; the result is periodic with period n samples.
inline std::vector<double> pink_noise(std::size_t n, double sample_period, double f_low, double f_high, double rms,
                                      unsigned long long seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  std::vector<std::complex<double>> spectrum(n, 0.0);
  const double df = 1.0 / (double(n) * sample_period);
  for (std::size_t k = 1; k < n / 2; ++k) {
    const double f = double(k) * df;
    const double ph = phase(rng);  // drawn for every line so the signal does not depend on the band
    if (f < f_low || f > f_high) continue;
    spectrum[k] = std::polar(1.0 / std::sqrt(f), ph);
    spectrum[n - k] = std::conj(spectrum[k]);
  }
  Eigen::FFT<double> fft;
  std::vector<double> x;
  fft.inv(x, spectrum);
  double s = 0.0;
  for (double v : x) s += v * v;
  const double scale = rms / std::sqrt(s / double(n));
  for (double& v : x) v *= scale;
  return x;
}

struct SimulatedRecord {
  double sample_period = 0.0;
  std::vector<double> u, x, yc, accel;  ///< noise-free outputs (tests add their own noise)
};

/// Simulates the actuator. `u_half` is the input on a grid of h/2 = sample_period/(2 oversample),
/// with u_half.size() = 2 oversample n; returns n output samples (u at the sample instants).
inline SimulatedRecord simulate_actuator(const ActuatorTruth& t, const std::vector<double>& u_half,
                                         double sample_period, int oversample) {
  const double h = sample_period / oversample;
  const double half = 0.5 * h;
  const double delay_steps = t.valve.delay / half;
  const long nd = std::lround(delay_steps);
  if (std::abs(delay_steps - double(nd)) > 1e-9) throw std::logic_error("delay must be a whole number of h/2");
  const StateSpace ss = actuator_state_space(t);
  // Exact step for a held input: exp([[A, B], [0, 0]] h) = [[Ad, Bd], [0, 1]], computed on the
  // diagonally scaled state z = S^-1 s (typical magnitudes) so the exponential sees a balanced
  // matrix: exp(S^-1 M S) = S^-1 exp(M) S.
  Eigen::Matrix<double, 8, 1> scale;
  scale << 1.0, t.valve.natural_frequency, 1e-5, 1e-5, 1e-4, 1e-2, 1e6, 1.0;
  Eigen::Matrix<double, 8, 8> aug = Eigen::Matrix<double, 8, 8>::Zero();
  aug.topLeftCorner<7, 7>() = ss.a * h;
  aug.topRightCorner<7, 1>() = ss.b * h;
  const Eigen::Matrix<double, 8, 8> scaled = scale.cwiseInverse().asDiagonal() * aug * scale.asDiagonal();
  const Eigen::Matrix<double, 8, 8> e = scale.asDiagonal() * scaled.exp() * scale.cwiseInverse().asDiagonal();
  const Eigen::Matrix<double, 7, 7> ad = e.topLeftCorner<7, 7>();
  const Eigen::Matrix<double, 7, 1> bd = e.topRightCorner<7, 1>();
  const Eigen::Matrix<double, 1, 7> cyc = yc_row(), cacc = accel_row(t);

  const std::size_t n = u_half.size() / (2 * std::size_t(oversample));
  SimulatedRecord r;
  r.sample_period = sample_period;
  Eigen::Matrix<double, 7, 1> s = Eigen::Matrix<double, 7, 1>::Zero();
  auto input = [&](long index) { return index >= 0 ? u_half[std::size_t(index)] : 0.0; };
  for (std::size_t i = 0; i < n; ++i) {
    const long base = long(i) * 2 * oversample;
    r.u.push_back(u_half[std::size_t(base)]);
    r.x.push_back(s(0));
    r.yc.push_back((cyc * s)(0));
    r.accel.push_back((cacc * s)(0));
    for (int j = 0; j < oversample; ++j) s = ad * s + bd * input(base + 2 * j + 1 - nd);
  }
  return r;
}

inline void add_noise(std::vector<double>& v, double sigma, unsigned long long seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, sigma);
  for (double& x : v) x += n(rng);
}

}  // namespace hydroid::testing
