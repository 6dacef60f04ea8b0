#include "ident/frequency/fit_lines.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ident/fit/problem_setup.h"

namespace hydroid::frequency::detail {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

std::vector<Line> select_lines(const Frf& frf, const FitOptions& o, std::string* why) {
  std::vector<Line> lines;
  if (frf.response.size() != frf.frequency.size()) {
    *why = "FRF has different numbers of frequencies and responses";
    return lines;
  }
  const bool has_coherence = frf.coherence.size() == frf.size();
  const bool has_sigma = frf.relative_sigma.size() == frf.size();
  const double n = frf.averages > 0.0 ? frf.averages : 1.0;
  for (std::size_t k = 0; k < frf.size(); ++k) {
    const double f = frf.frequency[k];
    if (!(f >= o.minimum_frequency && f <= o.maximum_frequency && f > 0.0)) continue;
    if (has_coherence && frf.coherence[k] < o.minimum_coherence) continue;
    if (!(std::abs(frf.response[k]) > 0.0) || !std::isfinite(std::abs(frf.response[k]))) continue;
    double sigma = 1.0;
    if (has_sigma) {
      sigma = frf.relative_sigma[k];
    } else if (has_coherence) {
      const double g2 = std::clamp(frf.coherence[k], 1e-12, 1.0);
      sigma = std::sqrt(1.0 - g2) / (std::sqrt(g2) * std::sqrt(2.0 * n));  // Bendat & Piersol (9.90)
    }
    lines.push_back({2.0 * kPi * f, frf.response[k], std::max(sigma, o.minimum_relative_sigma)});
  }
  if (lines.size() < 4) {
    std::ostringstream m;
    m << "only " << lines.size() << " FRF lines in the band [" << o.minimum_frequency << ", " << o.maximum_frequency
      << "] Hz with coherence >= " << o.minimum_coherence << "; at least 4 are needed";
    *why = m.str();
    lines.clear();
  }
  return lines;
}

double weighted_cost(const std::vector<Line>& lines, const std::vector<std::complex<double>>& model) {
  double cost = 0.0;
  for (std::size_t k = 0; k < lines.size(); ++k)
    cost += 0.5 * std::norm((model[k] - lines[k].h) / (std::abs(lines[k].h) * lines[k].sigma));
  return cost;
}

std::vector<std::complex<double>> measured_of(const std::vector<Line>& lines) {
  std::vector<std::complex<double>> h;
  for (const auto& l : lines) h.push_back(l.h);
  return h;
}


ceres::Solver::Options solver_options(const FitOptions& o) {
  // Tighter than a time-domain fit's defaults: a few dozen lines, each cheap, and the stages chain.
  fit::SolverSpec spec;
  spec.max_iterations = o.max_iterations;
  spec.function_tolerance = 1e-14;
  spec.gradient_tolerance = 1e-14;
  spec.parameter_tolerance = 1e-12;
  return fit::solver_options(spec);
}

std::optional<Eigen::MatrixXd> covariance_matrix(ceres::Problem& problem, double* block, int size) {
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance covariance(options);
  std::vector<std::pair<const double*, const double*>> blocks{{block, block}};
  if (!covariance.Compute(blocks, &problem)) return std::nullopt;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(size, size);
  if (!covariance.GetCovarianceBlock(block, block, c.data())) return std::nullopt;
  return Eigen::MatrixXd(c);
}

}  // namespace hydroid::frequency::detail
