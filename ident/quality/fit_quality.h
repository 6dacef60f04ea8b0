#pragma once
// Fit-quality metrics of one predicted signal against its measurement, the table a person reads at a
// glance, and the JSON stored as a parameter file's "fit_quality".
//
// RMSE, NRMSE, fit %, R^2, max |e| and the no-variance rule: error_metrics.h. Also here:
//   rel. error = ||e|| / ||tau||, when the model names a reference tau (an inverse model's measured
//              force: the relative error figure of identification benchmarks such as EMPS)
//   whiteness: r_e(k) = sum_t (e_t - ebar)(e_{t+k} - ebar) / sum_t (e_t - ebar)^2 for lags k = 1..25;
//              each within the 99 % band +-2.576/sqrt(N) of a white sequence. The residual counts as
//              white when at most one of the 25 lags lies outside (each lag leaves the band with 1 %
//              probability for white noise, so 0 or 1 excursions are expected).
//   independence of input u: r_eu(k) = sum_t (e_t - ebar)(u_{t-k} - ubar) / sqrt(sum (e-ebar)^2 sum (u-ubar)^2)
//              for k = -25..25, same band; independent when at most one of the 51 lags lies outside.
// Residual tests only say something when samples are not oversampled far beyond the dynamics; they
// are reported, never used to reject a fit.

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ident/quality/error_metrics.h"

namespace hydroid::quality {

struct QualityOptions {
  int max_lag = 25;           ///< lags 1..max_lag for whiteness, -max_lag..max_lag for cross-correlation
  double band_z = 2.576;      ///< 99 % two-sided normal quantile
  int allowed_excursions = 1; ///< lags outside the band still accepted as "white"/"independent"
  double noise_sigma = 0.0;   ///< the signal's sensor noise [unit]; 0 = unknown (only exact constants flagged)
};

struct SignalQuality {
  std::string experiment;  ///< experiment path (or label)
  std::string signal;      ///< signal name
  std::string unit;        ///< SI unit of the signal
  std::size_t samples = 0;
  double rmse = 0.0;           ///< [unit]
  double nrmse = 0.0;          ///< [-]
  double fit_percent = 0.0;    ///< [%]; NaN when without_variance
  bool without_variance = false;  ///< no variance beyond its noise (error_metrics.h): fit % and R^2 not meaningful
  double r_squared = 0.0;      ///< [-]
  double max_abs_error = 0.0;  ///< [unit]
  // Residual whiteness.
  double band = 0.0;                 ///< 2.576/sqrt(N)
  double max_autocorrelation = 0.0;  ///< max_k |r_e(k)|, k = 1..max_lag
  int autocorrelation_outside = 0;   ///< lags outside the band
  bool white = false;
  // Residual vs input.
  std::string input;                   ///< input signal used ("" = none tested)
  double max_cross_correlation = 0.0;  ///< max_k |r_eu(k)|
  int cross_correlation_outside = 0;
  bool independent = false;
  // Relative error against a reference quantity (NaN = not computed).
  std::string relative_error_reference;  ///< what tau is ("" = none)
  double relative_error = std::nan("");  ///< ||e|| / ||tau|| [-]
};

/// Metrics of `predicted` against `measured` (same length >= 2); `input` may be empty.
SignalQuality compute_signal_quality(const std::vector<double>& measured, const std::vector<double>& predicted,
                                     const std::vector<double>& input, const QualityOptions& options = {});

/// Sets q's relative error ||measured - predicted|| / ||reference|| (same lengths; NaN if ||reference|| = 0).
void add_relative_error(SignalQuality* q, const std::vector<double>& measured, const std::vector<double>& predicted,
                        const std::vector<double>& reference, const std::string& reference_name);

/// Normalised autocorrelation r(k), k = 0..max_lag, of x (mean removed).
std::vector<double> autocorrelation(const std::vector<double>& x, int max_lag);
/// Normalised cross-correlation r_xy(k), k = -max_lag..max_lag (index k + max_lag), of x_t and y_{t-k}.
std::vector<double> cross_correlation(const std::vector<double>& x, const std::vector<double>& y, int max_lag);

/// Fixed-width table, one row per signal, with a title line.
std::string format_quality_table(const std::vector<SignalQuality>& rows, const std::string& title);

nlohmann::json to_json(const SignalQuality& q);

}  // namespace hydroid::quality
