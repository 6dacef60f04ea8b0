#include "ident/report/decimate.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace hydroid {

DecimatedSeries decimate_min_max(const std::vector<double>& t, const std::vector<double>& y,
                                 std::size_t buckets) {
  assert(t.size() == y.size());
  assert(buckets > 0);
  const std::size_t n = std::min(t.size(), y.size());
  DecimatedSeries out;
  if (n <= 2 * buckets) {
    out.t.assign(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(n));
    out.y.assign(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(n));
    return out;
  }
  out.t.reserve(2 * buckets);
  out.y.reserve(2 * buckets);
  for (std::size_t b = 0; b < buckets; ++b) {
    // Bucket b holds samples [b·n/B, (b+1)·n/B): sizes differ by at most one, every sample is in one.
    const std::size_t begin = b * n / buckets;
    const std::size_t end = (b + 1) * n / buckets;
    std::size_t i_min = end, i_max = end;
    for (std::size_t i = begin; i < end; ++i) {
      if (!std::isfinite(y[i])) continue;
      if (i_min == end || y[i] < y[i_min]) i_min = i;
      if (i_max == end || y[i] > y[i_max]) i_max = i;
    }
    if (i_min == end) {
      out.t.push_back(t[begin]);
      out.y.push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    const std::size_t first = std::min(i_min, i_max), second = std::max(i_min, i_max);
    out.t.push_back(t[first]);
    out.y.push_back(y[first]);
    if (second != first) {
      out.t.push_back(t[second]);
      out.y.push_back(y[second]);
    }
  }
  return out;
}

std::vector<std::size_t> thin_scatter(const std::vector<double>& y, std::size_t max_points) {
  const std::size_t n = y.size();
  std::vector<std::size_t> kept;
  if (max_points == 0 || n == 0) return kept;
  const std::size_t stride = (n + max_points - 1) / max_points;
  std::size_t i_min = n, i_max = n;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(y[i])) continue;
    if (i_min == n || y[i] < y[i_min]) i_min = i;
    if (i_max == n || y[i] > y[i_max]) i_max = i;
  }
  for (std::size_t i = 0; i < n; i += stride) kept.push_back(i);
  for (std::size_t extreme : {i_min, i_max}) {
    if (extreme < n && extreme % stride != 0) kept.push_back(extreme);
  }
  std::sort(kept.begin(), kept.end());
  kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
  return kept;
}

}  // namespace hydroid
