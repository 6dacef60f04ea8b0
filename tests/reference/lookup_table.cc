#include "tests/reference/lookup_table.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace hydroid::reference {

LinearLookupTable::LinearLookupTable(std::vector<double> breakpoints, std::vector<double> values)
    : x_(std::move(breakpoints)), y_(std::move(values)) {
  if (x_.size() < 2 || x_.size() != y_.size())
    throw std::invalid_argument("LinearLookupTable: need >= 2 breakpoints and one value each");
  for (std::size_t k = 1; k < x_.size(); ++k)
    if (!(x_[k] > x_[k - 1])) throw std::invalid_argument("LinearLookupTable: breakpoints must increase");
  min_ = *std::min_element(y_.begin(), y_.end());
  max_ = *std::max_element(y_.begin(), y_.end());
}

double LinearLookupTable::operator()(double x) const {
  // Segment k spans [x_k, x_k+1]; the end segments continue beyond the table (linear extrapolation).
  const auto upper = std::upper_bound(x_.begin() + 1, x_.end() - 1, x);
  const std::size_t k = static_cast<std::size_t>(upper - x_.begin()) - 1;
  const double slope = (y_[k + 1] - y_[k]) / (x_[k + 1] - x_[k]);
  return y_[k] + slope * (x - x_[k]);
}


}  // namespace hydroid::reference
