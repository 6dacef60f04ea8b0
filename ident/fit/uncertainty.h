#pragma once
// Parameter uncertainty of a weighted least-squares fit, one unit for every fit kind (the fit
// engine's component fits, whole-system fits, frequency-domain stages): the solver-unit covariance
// from Ceres turned into SI, standard errors and correlation, with the warnings that qualify them
// (nearly unidentifiable pairs, rank-deficient Jacobian directions, estimates on a bound), and
// the propagation of an upstream stage's covariance into a stage that took its values as known.
//
//   Uncertainty u = uncertainty(free, solver_covariance(&problem, z, n), residual_variance(cost, m, n));
//   for (auto& w : rank_warnings(problem_jacobian(&problem), names)) u.warnings.push_back(w);

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace hydroid::fit {

/// One estimated parameter as the uncertainty unit sees it.
struct UncertainParameter {
  std::string name;
  double value = 0.0;                                         ///< estimate [SI]
  double lower = -std::numeric_limits<double>::infinity();   ///< search bounds [SI]
  double upper = std::numeric_limits<double>::infinity();
  double scale = 1.0;                                         ///< SI per solver unit (d value / d z)
};

struct Uncertainty {
  Eigen::MatrixXd covariance;                         ///< [SI], zero where not computed
  std::vector<std::optional<double>> standard_error;  ///< [SI], nullopt where not computed
  Eigen::MatrixXd correlation;                        ///< identity where not computed
  std::vector<std::string> warnings;
};

/// Residual variance s^2 = 2 cost / (residuals - unknowns), unknowns counting everything the
/// solver estimated (free parameters, segment states); 1 when there are no degrees of freedom.
double residual_variance(double cost, int residuals, int unknowns);

/// Covariance of `block` (`size` solver units) in `problem` at its current values, (J^T J)^-1 of
/// the weighted residuals: dense SVD with a pseudo-inverse (rank deficiency is a warning of
/// uncertainty(), not a failure) or sparse QR for large multiple-shooting problems. nullopt if
/// Ceres cannot compute it.
std::optional<Eigen::MatrixXd> solver_covariance(ceres::Problem* problem, const double* block, int size,
                                                 bool sparse = false);

/// The Jacobian of `problem`'s residuals (all parameter blocks, Ceres' column order) at its
/// current values.
Eigen::MatrixXd problem_jacobian(ceres::Problem* problem);

/// Standard errors, SI covariance scale_a scale_b s^2 C(a, b) and correlation of `free` from the
/// solver-unit covariance C (nullopt: a "no standard errors" warning saying `why_no_covariance`,
/// e.g. quality::rank_deficiency's directions), and warnings: pairs with |corr| > 0.95 and
/// estimates within 1e-6 of the span from a bound.
Uncertainty uncertainty(const std::vector<UncertainParameter>& free, const std::optional<Eigen::MatrixXd>& covariance,
                        double residual_variance, const std::string& why_no_covariance = "");

/// Null-space directions of `jacobian` (columns named by `names`; none when they differ in number),
/// as quality/null_space.h finds them: one warning per direction naming the parameters it combines.
std::vector<std::string> rank_warnings(const Eigen::MatrixXd& jacobian, const std::vector<std::string>& names);

/// Covariance of a downstream estimate with the uncertainty of the upstream values it took as
/// known added (the delta method): the downstream optimum moves by S du with
/// S = -(Jd^T Jd)^-1 Jd^T Ju, so Sigma_d + S Sigma_u S^T. `jd` (residuals x downstream) and `ju`
/// (residuals x upstream) are Jacobians of the same weighted residuals at the estimate, in the
/// units of `downstream` and `upstream` covariances.
Eigen::MatrixXd with_upstream_covariance(const Eigen::MatrixXd& downstream, const Eigen::MatrixXd& jd,
                                         const Eigen::MatrixXd& ju, const Eigen::MatrixXd& upstream);

}  // namespace hydroid::fit
