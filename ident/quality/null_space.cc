#include "ident/quality/null_space.h"

#include <fmt/format.h>

#include <ceres/crs_matrix.h>

#include <Eigen/SVD>
#include <cmath>

namespace hydroid::quality {

std::vector<UnidentifiableDirection> unidentifiable_directions(Eigen::MatrixXd jacobian,
                                                               const std::vector<std::string>& names,
                                                               double ratio) {
  std::vector<UnidentifiableDirection> out;
  if (jacobian.cols() == 0 || jacobian.rows() == 0) return out;
  const Eigen::VectorXd norms = jacobian.colwise().norm();
  for (Eigen::Index c = 0; c < jacobian.cols(); ++c)
    if (norms[c] > 0.0) jacobian.col(c) /= norms[c];
  // Fewer residuals than parameters: the full V holds the directions of the missing (zero) singular values.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(
      jacobian, jacobian.rows() < jacobian.cols() ? Eigen::ComputeFullV : Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  for (Eigen::Index k = 0; k < jacobian.cols(); ++k) {
    const double value = k < sv.size() ? sv[k] : 0.0;
    if (value > ratio * sv[0]) continue;
    UnidentifiableDirection d;
    d.singular_value_ratio = sv[0] > 0.0 ? value / sv[0] : 0.0;
    const Eigen::VectorXd v = svd.matrixV().col(k);
    for (Eigen::Index c = 0; c < v.size(); ++c)
      if (std::abs(v[c]) > 0.1) d.direction += fmt::format(" {:+.2f}*{}", v[c], names[static_cast<std::size_t>(c)]);
    out.push_back(d);
  }
  return out;
}

std::string rank_deficiency(ceres::Problem& problem, const std::vector<double*>& blocks,
                            const std::vector<std::string>& names) {
  ceres::Problem::EvaluateOptions options;
  options.parameter_blocks = blocks;
  ceres::CRSMatrix crs;
  if (!problem.Evaluate(options, nullptr, nullptr, nullptr, &crs)) return "";
  if (crs.num_cols != static_cast<int>(names.size())) return "";
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int row = 0; row < crs.num_rows; ++row)
    for (int k = crs.rows[std::size_t(row)]; k < crs.rows[std::size_t(row) + 1]; ++k)
      jacobian(row, crs.cols[std::size_t(k)]) = crs.values[std::size_t(k)];
  std::string out;
  for (const auto& d : unidentifiable_directions(jacobian, names)) out += (out.empty() ? "" : "; ") + describe(d);
  return out;
}

std::string describe(const UnidentifiableDirection& d) {
  return fmt::format("rank-deficient Jacobian (singular value ratio {:.1e}): the data cannot separate the direction{} "
                     "(column-normalised units)",
                     d.singular_value_ratio, d.direction);
}

}  // namespace hydroid::quality
