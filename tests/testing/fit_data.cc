#include "tests/testing/fit_data.h"

#include <cmath>
#include <random>

namespace hydroid::testing {

std::vector<double> multisine(const std::vector<double>& t, const std::vector<double>& frequencies, double amplitude,
                              unsigned seed, bool zero_start) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  std::vector<double> phi;
  for (std::size_t k = 0; k < frequencies.size(); ++k) phi.push_back(zero_start ? 0.0 : phase(rng));
  std::vector<double> u(t.size(), 0.0);
  for (std::size_t i = 0; i < t.size(); ++i)
    for (std::size_t k = 0; k < frequencies.size(); ++k) u[i] += amplitude * std::sin(2.0 * M_PI * frequencies[k] * t[i] + phi[k]);
  return u;
}

std::vector<double> uniform_time(double duration, double rate) {
  std::vector<double> t;
  const auto n = static_cast<std::size_t>(std::llround(duration * rate));
  for (std::size_t k = 0; k <= n; ++k) t.push_back(static_cast<double>(k) / rate);
  return t;
}
}  // namespace hydroid::testing
