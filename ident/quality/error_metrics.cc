#include "ident/quality/error_metrics.h"

#include <algorithm>
#include <cassert>

namespace hydroid::quality {

bool has_no_variance(double std_dev, double sigma) {
  return !(std_dev > 0.0) || (sigma > 0.0 && std_dev <= kNoVarianceFactor * sigma);
}

ErrorMetrics error_metrics(const std::vector<double>& measured, const std::vector<double>& residual,
                           double noise_sigma) {
  assert(measured.size() == residual.size());
  ErrorMetrics m;
  const std::size_t n = std::min(measured.size(), residual.size());
  m.samples = n;
  if (n == 0) return m;
  double ybar = 0.0;
  for (std::size_t i = 0; i < n; ++i) ybar += measured[i];
  ybar /= static_cast<double>(n);
  double sse = 0.0, sst = 0.0, normalised = 0.0, ymin = measured[0], ymax = measured[0];
  for (std::size_t i = 0; i < n; ++i) {
    const double e = residual[i];
    sse += e * e;
    sst += (measured[i] - ybar) * (measured[i] - ybar);
    if (noise_sigma > 0.0) normalised += e * e / (noise_sigma * noise_sigma);
    ymin = std::min(ymin, measured[i]);
    ymax = std::max(ymax, measured[i]);
    m.max_abs_error = std::max(m.max_abs_error, std::abs(e));
  }
  const double count = static_cast<double>(n);
  m.rmse = std::sqrt(sse / count);
  m.range = ymax - ymin;
  if (m.range > 0.0) m.nrmse = m.rmse / m.range;
  m.std_dev = std::sqrt(sst / count);
  m.without_variance = has_no_variance(m.std_dev, noise_sigma);
  if (!m.without_variance && sst > 0.0) {
    m.fit_percent = 100.0 * (1.0 - std::sqrt(sse) / std::sqrt(sst));
    m.r_squared = 1.0 - sse / sst;
  }
  if (noise_sigma > 0.0) m.mean_square = normalised / count;
  return m;
}

}  // namespace hydroid::quality
