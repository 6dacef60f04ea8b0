#pragma once
// Friction test data with known truth (shared by the friction fit and `hydroid fit` tests).
//
// Truth path: the piston velocity is an analytic two-sine v(t) with analytic acceleration a(t); the
// chamber pressures are solved from the exact balance pA·A_A - pB·A_B = m a + F_f(v) + F_0 at the true
// velocity, then corrupted (noise, 1 kPa ADC steps); the fit sees a noisy velocity and acceleration.

#include <cmath>
#include <string>
#include <vector>

#include "fit_test_support.h"
#include "models/friction/friction.h"

namespace hydroid::fit::testing {

constexpr double kAreaA = 7.854e-3, kAreaB = 5.027e-3;
constexpr double kPressureSigma = 20e3;  // Pa per transducer
// Force noise of pA·A_A - pB·A_B: sqrt((20 kPa·A_A)^2 + (20 kPa·A_B)^2) = 186 N (quantisation of
// 1 kPa adds (1 kPa)^2/12 per sensor, negligible).
inline const double kForceSigma = std::hypot(kPressureSigma * kAreaA, kPressureSigma * kAreaB);

struct FrictionTruth {
  double Fs = 1200.0, Fc = 800.0, vs = 0.02, b = 3000.0;   // positive (or symmetric) branch
  double Fs_n = 1500.0, Fc_n = 950.0, vs_n = 0.03, b_n = 2000.0;  // negative branch (asymmetric)
  double m = 150.0, F0 = 400.0;
};

inline double true_friction(double v, const FrictionTruth& t, bool asymmetric) {
  FrictionParams<double> pos{t.Fs, t.Fc, t.vs, t.b};
  if (!asymmetric) return friction_force(v, pos);
  FrictionParams<double> neg{t.Fs_n, t.Fc_n, t.vs_n, t.b_n};
  return friction_force(v, AsymmetricFrictionParams<double>{pos, neg});
}

/// Velocity: sum of two sines (amplitudes in m/s, frequencies in Hz).
inline Experiment friction_experiment(const std::string& label, const FrictionTruth& truth, bool asymmetric, unsigned seed,
                               double amp1, double f1, double amp2, double f2, double duration = 8.0) {
  const std::vector<double> t = uniform_time(duration, 2e-3);
  Sensor pa_sensor(seed, kPressureSigma, 1e3), pb_sensor(seed + 1, kPressureSigma, 1e3);
  Sensor v_sensor(seed + 2, 2e-5), a_sensor(seed + 3, 0.01);
  std::vector<double> v, a, pA, pB;
  const double w1 = 2 * M_PI * f1, w2 = 2 * M_PI * f2;
  for (const double tk : t) {
    const double vk = amp1 * std::sin(w1 * tk) + amp2 * std::sin(w2 * tk + 0.3);
    const double ak = amp1 * w1 * std::cos(w1 * tk) + amp2 * w2 * std::cos(w2 * tk + 0.3);
    const double force = truth.m * ak + true_friction(vk, truth, asymmetric) + truth.F0;
    const double pb = 2.0e6 + 0.5e6 * std::sin(0.7 * tk);
    const double pa = (force + pb * kAreaB) / kAreaA;
    v.push_back(v_sensor(vk));
    a.push_back(a_sensor(ak));
    pA.push_back(pa_sensor(pa));
    pB.push_back(pb_sensor(pb));
  }
  Experiment e = make_experiment(label, t);
  add_signal(e, "v", v);
  add_signal(e, "a", a);
  add_signal(e, "pA", pA);
  add_signal(e, "pB", pB);
  return e;
}


}  // namespace hydroid::fit::testing
