#pragma once
// The error figures of one predicted signal against its measurement: the single definition that
// fit summaries (fit_quality.h), reports and the diagnosis all use.
//
// Definitions (y measured, e = y - yh the residual, N samples, ybar = mean(y), sigma the sensor's
// noise standard deviation):
//   RMSE        = sqrt(sum e^2 / N)
//   NRMSE       = RMSE / (max(y) - min(y))                  (range-normalised; 0 = perfect)
//   fit %       = 100 (1 - ||e|| / ||y - ybar||)             (MATLAB System Identification Toolbox,
//                                                             `compare`; 100 = perfect, can be < 0)
//   R^2         = 1 - sum e^2 / sum (y - ybar)^2
//   mean square = sum (e / sigma)^2 / N                      (1 = the noise floor)
//   no variance: a signal whose standard deviation sqrt(sum (y - ybar)^2 / N) is at most
//              kNoVarianceFactor x sigma (or exactly constant) carries no excursion beyond its noise:
//              its fit % and R^2 would compare noise with noise (a held supply pressure scores ~0 %
//              under a perfect model), so they are NaN for it.

#include <cmath>
#include <cstddef>
#include <vector>

namespace hydroid::quality {

/// Standard deviation of a signal, in its noise sigmas, up to which it has no variance beyond its
/// noise: white noise alone gives 1; 2 leaves room for the scatter of a short record's estimate and
/// for a slow drift of the size of the noise, while any channel the model is fitted to move lies
/// far above (the diagnosis cases' pressures swing by 100 sigma and more).
constexpr double kNoVarianceFactor = 2.0;

/// True when a signal with standard deviation `std_dev` has no variance beyond its noise `sigma`
/// (sigma <= 0: only when it is exactly constant).
bool has_no_variance(double std_dev, double sigma);

struct ErrorMetrics {
  std::size_t samples = 0;
  double rmse = std::nan("");         ///< [unit]
  double range = 0.0;                 ///< max(y) - min(y) [unit]
  double std_dev = 0.0;               ///< of the measurement [unit]
  double nrmse = std::nan("");        ///< [-]; NaN when the range is 0
  bool without_variance = false;      ///< no variance beyond its noise (see above)
  double fit_percent = std::nan("");  ///< [%]; NaN without variance
  double r_squared = std::nan("");    ///< [-]; NaN without variance
  double max_abs_error = 0.0;         ///< [unit]
  double mean_square = std::nan("");  ///< [-]; NaN unless sigma > 0
};

/// Figures of `residual` (e = measured - predicted, sample by sample; what a sample that cannot be
/// predicted counts as is the caller's choice) against `measured` (same length; empty gives
/// samples = 0 and NaN figures). `noise_sigma` [unit] is the sensor's noise, 0 = unknown.
ErrorMetrics error_metrics(const std::vector<double>& measured, const std::vector<double>& residual,
                           double noise_sigma = 0.0);

}  // namespace hydroid::quality
