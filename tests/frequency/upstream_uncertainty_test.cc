// The hydraulic stage's standard errors cover the truth at the stated rate when the valve and
// mechanics values it takes as known are themselves estimates (issue 15: a chained stage's σ used
// to ignore them). Repeated noise draws: FRFs of the appendix actuator's state-space model
// (actuator_simulation.h, not the appendix transfer functions the stages fit) on 1 Hz lines from
// 1 to 200 Hz, each line multiplied by 1 + eps (n_re + j n_im) with n ~ N(0, 1) and eps its stated
// relative 1σ (the weighting's noise model, frf_fit.h), then fit_valve -> fit_mechanical ->
// fit_hydraulic. The spool-position and accelerometer FRFs are noisier (2 % per line) than the
// LVDT's yc/u (0.5 %), as on a rig whose spool sensor is the weak channel.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <random>
#include <vector>

#include "ident/frequency/frf_fit.h"
#include "tests/frequency/actuator_simulation.h"

namespace hydroid {
namespace {

constexpr double kUpstreamSigma = 0.02;    // x/u and a/yc: 2 % per line (0.17 dB, 1.1 deg)
constexpr double kHydraulicSigma = 0.005;  // yc/u: 0.5 % per line
constexpr int kDraws = 600;  // ~12 ms per chain of three fits

struct Draws {
  // Standardised errors (estimate - truth) / sigma of Kv, B, Cb.
  std::vector<double> with_upstream[3], without_upstream[3];
};

const Draws& draws() {
  static const Draws d = [] {
    const auto truth = testing::table2_truth();
    std::vector<double> f;
    std::vector<testing::StateSpaceResponse> r;
    for (int k = 1; k <= 200; ++k) {
      f.push_back(k);
      r.push_back(testing::state_space_response(truth, 2.0 * M_PI * k));
    }
    std::mt19937_64 rng(1508);
    std::normal_distribution<double> n(0.0, 1.0);
    auto noisy = [&](double eps, auto response_of) {
      frequency::Frf out;
      out.frequency = f;
      for (std::size_t k = 0; k < f.size(); ++k) {
        const double re = n(rng), im = n(rng);
        out.response.push_back(response_of(r[k]) * std::complex<double>(1.0 + eps * re, eps * im));
        out.relative_sigma.push_back(eps);
      }
      return out;
    };
    frequency::FitOptions band;
    band.minimum_frequency = 1.0;
    band.maximum_frequency = 200.0;
    const auto& h = truth.hydraulics;
    const double value[3] = {h.flow_coefficient, h.bulk_modulus, h.bleed};
    Draws out;
    for (int draw = 0; draw < kDraws; ++draw) {
      const frequency::Frf x_over_u = noisy(kUpstreamSigma, [](const auto& s) { return s.x; });
      const frequency::Frf a_over_yc = noisy(kUpstreamSigma, [](const auto& s) { return s.accel / s.yc; });
      const frequency::Frf yc_over_u = noisy(kHydraulicSigma, [](const auto& s) { return s.yc; });
      const auto valve = frequency::fit_valve(x_over_u, band);
      const auto mech = frequency::fit_mechanical(a_over_yc, truth.mechanics.table_mass, band);
      if (!valve.ok || !mech.ok) throw std::runtime_error(valve.reason + mech.reason);
      const frequency::UpstreamCovariance upstream = frequency::upstream_covariance(valve, mech);
      const auto fit = frequency::fit_hydraulic(yc_over_u, valve.refined, mech.refined, h, band, &upstream);
      if (!fit.ok || !fit.upstream_included) throw std::runtime_error("hydraulic fit: " + fit.reason);
      const double estimate[3] = {fit.refined.flow_coefficient, fit.refined.bulk_modulus, fit.refined.bleed};
      const double with[3] = {fit.refined_sigma.flow_coefficient, fit.refined_sigma.bulk_modulus, fit.refined_sigma.bleed};
      const double own[3] = {fit.own_sigma.flow_coefficient, fit.own_sigma.bulk_modulus, fit.own_sigma.bleed};
      for (int i = 0; i < 3; ++i) {
        out.with_upstream[i].push_back((estimate[i] - value[i]) / with[i]);
        out.without_upstream[i].push_back((estimate[i] - value[i]) / own[i]);
      }
    }
    return out;
  }();
  return d;
}

double mean(const std::vector<double>& z) {
  double s = 0.0;
  for (double v : z) s += v;
  return s / static_cast<double>(z.size());
}

double mean_square(const std::vector<double>& z) {
  double s = 0.0;
  for (double v : z) s += v * v;
  return s / static_cast<double>(z.size());
}

double share_within(const std::vector<double>& z, double k) {
  int inside = 0;
  for (double v : z) inside += std::abs(v) < k ? 1 : 0;
  return static_cast<double>(inside) / static_cast<double>(z.size());
}

const char* const kNames[3] = {"Kv", "B", "Cb"};

// Calibrated: over 600 draws the variance of z is 1 with a standard deviation of sqrt(2/600) =
// 0.058 for Gaussian z, so [0.83, 1.17] is +-3 standard deviations. The estimates carry a small
// second-order bias (measured +0.2 sigma for Kv, +0.3 sigma for B: the noise enters the upstream
// fits nonlinearly), bounded at 0.4 sigma; with it the share within 2 sigma is 0.948 or more, with a
// binomial standard deviation of 0.009, so >= 0.92 is 3 below.
TEST(UpstreamUncertainty, HydraulicSigmaCoversTheTruthWithTheUpstreamCovariance) {
  for (int i = 0; i < 3; ++i) {
    const std::vector<double>& z = draws().with_upstream[i];
    const double bias = mean(z), variance = mean_square(z) - bias * bias;
    const double within2 = share_within(z, 2.0);
    std::printf("  %s: mean z %+.3f, variance of z %.3f, within 2 sigma %.3f (without upstream: mean z^2 %.3f, "
                "within 2 sigma %.3f)\n",
                kNames[i], bias, variance, within2, mean_square(draws().without_upstream[i]),
                share_within(draws().without_upstream[i], 2.0));
    EXPECT_GT(variance, 0.83) << kNames[i];
    EXPECT_LT(variance, 1.17) << kNames[i];
    EXPECT_LT(std::abs(bias), 0.4) << kNames[i];
    EXPECT_GE(within2, 0.92) << kNames[i];
  }
}

// Without the upstream covariance every refined sigma is too small, by more than sqrt(3) (measured
// mean z^2 3.9 for Kv, 5.9 for B, 7.2 for Cb): the valve's and the mechanics' errors move the
// hydraulic values more than the yc/u lines' own noise does.
TEST(UpstreamUncertainty, OwnSigmaAloneUnderstatesTheErrors) {
  for (int i = 0; i < 3; ++i) EXPECT_GT(mean_square(draws().without_upstream[i]), 3.0) << kNames[i];
}

}  // namespace
}  // namespace hydroid
