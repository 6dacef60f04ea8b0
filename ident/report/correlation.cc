#include "ident/report/correlation.h"

#include <cassert>
#include <cmath>
#include <numeric>

namespace hydroid {
namespace {

std::vector<double> centred(const std::vector<double>& x) {
  if (x.empty()) return {};
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  std::vector<double> c(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) c[i] = x[i] - mean;
  return c;
}

// Σ_t a[t + k] b[t] over the t where both indices exist (k may be negative).
double lagged_sum(const std::vector<double>& a, const std::vector<double>& b, int k) {
  const long n = static_cast<long>(a.size());
  double sum = 0.0;
  for (long t = std::max(0L, -static_cast<long>(k)); t < n && t + k < n; ++t) {
    sum += a[static_cast<std::size_t>(t + k)] * b[static_cast<std::size_t>(t)];
  }
  return sum;
}

}  // namespace

std::vector<double> normalised_autocorrelation(const std::vector<double>& e, int max_lag) {
  assert(max_lag >= 0);
  std::vector<double> r(static_cast<std::size_t>(max_lag) + 1, 0.0);
  const std::vector<double> c = centred(e);
  const double c0 = lagged_sum(c, c, 0);
  if (!(c0 > 0.0)) return r;  // constant residual: no correlation to show
  for (int k = 0; k <= max_lag; ++k) r[static_cast<std::size_t>(k)] = lagged_sum(c, c, k) / c0;
  return r;
}

std::vector<double> normalised_cross_correlation(const std::vector<double>& e,
                                                 const std::vector<double>& u, int max_lag) {
  assert(max_lag >= 0);
  assert(e.size() == u.size());
  std::vector<double> r(2 * static_cast<std::size_t>(max_lag) + 1, 0.0);
  const std::vector<double> ce = centred(e), cu = centred(u);
  const double norm = std::sqrt(lagged_sum(ce, ce, 0) * lagged_sum(cu, cu, 0));
  if (!(norm > 0.0)) return r;
  for (int k = -max_lag; k <= max_lag; ++k) {
    r[static_cast<std::size_t>(k + max_lag)] = lagged_sum(ce, cu, k) / norm;
  }
  return r;
}

}  // namespace hydroid
