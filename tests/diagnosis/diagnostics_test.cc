// Residual diagnostics on synthetic residuals: each hidden signature is found by its diagnostic
// and pure white noise stays below the noticeable score (3).

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ident/diagnosis/diagnostics.h"

namespace hydroid::diagnosis {
namespace {

struct Record {
  std::vector<double> t, v, noise;
};

// 4 s at 1 kHz: velocity a 1.3 Hz sine plus 0.4 Hz, noise N(0, 1) from a seeded engine.
Record record(unsigned seed) {
  Record r;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 4000; ++k) {
    const double t = k * 1e-3;
    r.t.push_back(t);
    r.v.push_back(0.1 * std::sin(2 * M_PI * 1.3 * t) + 0.03 * std::sin(2 * M_PI * 0.4 * t + 1.0));
    r.noise.push_back(n(rng));
  }
  return r;
}

TEST(VelocityRegression, CoulombStepIsTheSignTerm) {
  const Record r = record(1);
  std::vector<double> e;
  for (std::size_t k = 0; k < r.t.size(); ++k) e.push_back(0.8 * std::tanh(r.v[k] / 2e-3) + r.noise[k]);
  const Finding f = velocity_regression("pB", e, 1.0, r.v);
  // Step 2 x 0.8 = 1.6; the smoothed-sign regressor (width 2 % of 0.13 m/s) differs slightly from
  // tanh(v / 2 mm/s), and noise of 1 over 4000 samples gives se ~ 0.03: 10 % tolerance.
  EXPECT_NEAR(f.numbers["step_at_zero_velocity"].get<double>(), 1.6, 0.16);
  EXPECT_GT(f.points_to.at(Effect::coulomb_friction), 10.0);
  EXPECT_GT(f.points_to.at(Effect::coulomb_friction), f.points_to.at(Effect::viscous_friction));
}

TEST(VelocityRegression, ViscousSlopeIsTheSlopeTerm) {
  const Record r = record(2);
  std::vector<double> e;
  for (std::size_t k = 0; k < r.t.size(); ++k) e.push_back(20.0 * r.v[k] + r.noise[k]);
  const Finding f = velocity_regression("F", e, 1.0, r.v);
  EXPECT_NEAR(f.numbers["slope"].get<double>(), 20.0, 2.0);  // se ~ 1/(0.07 sqrt(4000)) ~ 0.2, x 10 margin
  EXPECT_GT(f.points_to.at(Effect::viscous_friction), 10.0);
  EXPECT_GT(f.points_to.at(Effect::viscous_friction), f.points_to.at(Effect::coulomb_friction));
}

TEST(VelocityRegression, WhiteNoiseScoresBelowThree) {
  for (unsigned seed = 3; seed < 8; ++seed) {
    const Record r = record(seed);
    const Finding f = velocity_regression("pA", r.noise, 1.0, r.v);
    // |t| of 3 regressors of white noise: P(max > 3.5) ~ 0.15 %.
    EXPECT_LT(f.score, 3.5) << "seed " << seed;
  }
}

TEST(LagRegression, RecoversADelay) {
  const Record r = record(9);
  const double D = 0.012;
  std::vector<double> y, yhat, e;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const double t = r.t[k];
    yhat.push_back(std::sin(2 * M_PI * 1.3 * t));
    y.push_back(std::sin(2 * M_PI * 1.3 * (t - D)) + 0.01 * r.noise[k]);
    e.push_back(y.back() - yhat.back());
  }
  const Finding f = lag_regression("y", r.t, e, 0.01, yhat, yhat);
  // First-order expansion: the estimate is D within the curvature term (wD)^2/6 ~ 1 %, 5 % allowed.
  EXPECT_NEAR(f.numbers["apparent_delay"].get<double>(), D, 0.05 * D);
  EXPECT_GT(f.points_to.at(Effect::transport_delay), 10.0);
  EXPECT_NEAR(f.starts.at("valve.delay"), D, 0.05 * D);
}

TEST(RegressOn, LeakageSignatureAgainstPressureDifference) {
  const Record r = record(10);
  std::vector<double> dp, e, e0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    dp.push_back(5e6 * std::sin(2 * M_PI * 0.7 * r.t[k]));
    e.push_back(1e-7 * dp.back() + r.noise[k]);
    e0.push_back(r.noise[k]);
  }
  const Finding f = regress_on("leak", "v", e, 1.0, dp, "pA - pB", "Pa", {{Effect::internal_leakage, 1.0}});
  EXPECT_NEAR(f.numbers["slope"].get<double>(), 1e-7, 1e-8);
  EXPECT_GT(f.points_to.at(Effect::internal_leakage), 10.0);
  const Finding g = regress_on("leak", "v", e0, 1.0, dp, "pA - pB", "Pa", {{Effect::internal_leakage, 1.0}});
  EXPECT_LT(g.score, 3.5);
}

TEST(HoldDrift, FindsAPressureRampWhileTheCommandRests) {
  std::vector<double> t, u, e;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 3000; ++k) {
    t.push_back(k * 1e-3);
    const bool hold = k >= 1000 && k < 2000;
    u.push_back(hold ? 0.0 : 0.3 * std::sin(2 * M_PI * 2.0 * t.back()));
    e.push_back((hold ? 20.0 * (t.back() - 1.0) : 0.0) + n(rng));
  }
  const Finding f = hold_drift("pA", t, e, 1.0, u, 0.1);
  EXPECT_EQ(f.numbers["hold_phases"].get<int>(), 1);
  EXPECT_NEAR(f.numbers["largest_slope"].get<double>(), 20.0, 1.0);  // se = sqrt(12/1000)/1 s ~ 0.11
  EXPECT_GT(f.points_to.at(Effect::internal_leakage), 10.0);
}

TEST(SpectralPeak, FindsAResonanceAndNotWhiteNoise) {
  const Record r = record(12);
  std::vector<double> e;
  for (std::size_t k = 0; k < r.t.size(); ++k) e.push_back(r.noise[k] + 0.5 * std::sin(2 * M_PI * 87.0 * r.t[k]));
  const Finding f = spectral_peak("pA", r.t, e, 1.0);
  EXPECT_NEAR(f.numbers["peak_frequency"].get<double>(), 87.0, 2.0);  // bin width 1000/1024 Hz
  EXPECT_GT(f.score, 10.0);
  for (unsigned seed = 13; seed < 17; ++seed) {
    const Record w = record(seed);
    EXPECT_LT(spectral_peak("pA", w.t, w.noise, 1.0).score, 3.0) << "seed " << seed;
  }
}

TEST(NullBand, LargerErrorNearNull) {
  const Record r = record(18);
  std::vector<double> x, e;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    x.push_back(r.v[k] * 5.0);
    e.push_back(r.noise[k] * (std::abs(x.back()) < 0.03 ? 3.0 : 1.0));
  }
  const Finding f = null_band("pA", e, 1.0, x, 0.03);
  EXPECT_GT(f.score, 5.0);
  EXPECT_GT(f.numbers["mean_square_inside"].get<double>(), 5.0);  // 9 expected, sampling scatter
}

TEST(RunDiagnostics, StrongestFirstAndEffectScores) {
  const Record r = record(19);
  DiagnosticData d;
  d.time = r.t;
  d.simulated["v"] = r.v;
  std::vector<double> e;
  for (std::size_t k = 0; k < r.t.size(); ++k) e.push_back(0.8 * std::tanh(r.v[k] / 2e-3) + r.noise[k]);
  d.residual["pB"] = e;
  d.sigma["pB"] = 1.0;
  const std::vector<Finding> f = run_diagnostics(d);
  ASSERT_FALSE(f.empty());
  for (std::size_t k = 1; k < f.size(); ++k) EXPECT_GE(f[k - 1].score, f[k].score);
  const auto s = effect_scores(f);
  EXPECT_GT(s.at(Effect::coulomb_friction), s.at(Effect::viscous_friction));
}

}  // namespace
}  // namespace hydroid::diagnosis
