#include "ident/fit/uncertainty.h"

#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "ident/quality/null_space.h"

namespace hydroid::fit {

double residual_variance(double cost, int residuals, int unknowns) {
  return residuals > unknowns ? 2.0 * cost / (residuals - unknowns) : 1.0;
}

std::optional<Eigen::MatrixXd> solver_covariance(ceres::Problem* problem, const double* block, int size, bool sparse) {
  ceres::Covariance::Options o;
  if (sparse) {
    o.algorithm_type = ceres::SPARSE_QR;
  } else {
    o.algorithm_type = ceres::DENSE_SVD;
    o.null_space_rank = -1;  // pseudo-inverse: rank deficiency is reported by rank_warnings
  }
  ceres::Covariance covariance(o);
  const std::vector<std::pair<const double*, const double*>> blocks{{block, block}};
  if (!covariance.Compute(blocks, problem)) return std::nullopt;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(size, size);
  if (!covariance.GetCovarianceBlock(block, block, c.data())) return std::nullopt;
  return Eigen::MatrixXd(c);
}

Eigen::MatrixXd problem_jacobian(ceres::Problem* problem) {
  ceres::CRSMatrix crs;
  problem->Evaluate(ceres::Problem::EvaluateOptions(), nullptr, nullptr, nullptr, &crs);
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r)
    for (int k = crs.rows[static_cast<std::size_t>(r)]; k < crs.rows[static_cast<std::size_t>(r) + 1]; ++k)
      j(r, crs.cols[static_cast<std::size_t>(k)]) = crs.values[static_cast<std::size_t>(k)];
  return j;
}

Uncertainty uncertainty(const std::vector<UncertainParameter>& free, const std::optional<Eigen::MatrixXd>& covariance,
                        double residual_variance, const std::string& why_no_covariance) {
  const Eigen::Index n = static_cast<Eigen::Index>(free.size());
  Uncertainty u;
  u.covariance = Eigen::MatrixXd::Zero(n, n);
  u.standard_error.assign(free.size(), std::nullopt);
  if (covariance && covariance->rows() == n && covariance->cols() == n) {
    for (Eigen::Index a = 0; a < n; ++a)
      for (Eigen::Index c = 0; c < n; ++c)
        u.covariance(a, c) = (*covariance)(a, c) * free[static_cast<std::size_t>(a)].scale *
                             free[static_cast<std::size_t>(c)].scale * residual_variance;
    for (Eigen::Index a = 0; a < n; ++a)
      if (u.covariance(a, a) >= 0.0) u.standard_error[static_cast<std::size_t>(a)] = std::sqrt(u.covariance(a, a));
  } else if (n > 0) {
    u.warnings.push_back("no standard errors: " + (why_no_covariance.empty()
                                                       ? std::string("the covariance of the estimate could not be computed")
                                                       : why_no_covariance));
  }
  u.correlation = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index c = 0; c < n; ++c) {
      const double d = std::sqrt(u.covariance(a, a) * u.covariance(c, c));
      if (a != c && d > 0.0) u.correlation(a, c) = u.covariance(a, c) / d;
    }
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index c = a + 1; c < n; ++c)
      if (std::abs(u.correlation(a, c)) > 0.95)
        u.warnings.push_back(fmt::format("nearly unidentifiable: {} and {} are correlated (corr = {:+.3f})",
                                         free[static_cast<std::size_t>(a)].name, free[static_cast<std::size_t>(c)].name,
                                         u.correlation(a, c)));
  for (const UncertainParameter& p : free) {
    const double span = p.upper - p.lower;
    if (!std::isfinite(span)) continue;
    const bool at_lower = std::abs(p.value - p.lower) < 1e-6 * span;
    if (at_lower || std::abs(p.value - p.upper) < 1e-6 * span)
      u.warnings.push_back(fmt::format("{} = {:.6g} is at its {} bound; its standard error assumes an interior optimum",
                                       p.name, p.value, at_lower ? "lower" : "upper"));
  }
  return u;
}

std::vector<std::string> rank_warnings(const Eigen::MatrixXd& jacobian, const std::vector<std::string>& names) {
  std::vector<std::string> out;
  if (static_cast<std::size_t>(jacobian.cols()) != names.size()) return out;
  for (const auto& d : quality::unidentifiable_directions(jacobian, names)) out.push_back(quality::describe(d));
  return out;
}

Eigen::MatrixXd with_upstream_covariance(const Eigen::MatrixXd& downstream, const Eigen::MatrixXd& jd,
                                         const Eigen::MatrixXd& ju, const Eigen::MatrixXd& upstream) {
  // S = -(Jd^T Jd)^+ Jd^T Ju, by a complete orthogonal decomposition (pseudo-inverse where Jd is
  // rank-deficient, as the downstream covariance itself is).
  const Eigen::MatrixXd s = -jd.completeOrthogonalDecomposition().solve(ju);
  return downstream + s * upstream * s.transpose();
}

}  // namespace hydroid::fit
