#pragma once
// Which combinations of parameters the data cannot separate: the near-null space of the Jacobian of
// the residuals, the reason a covariance is rank deficient. Columns are normalised first (units and
// scales must not decide), then every right singular vector whose singular value is below
// `ratio` x the largest names the parameters with a component above 0.1.

#include <ceres/problem.h>

#include <Eigen/Core>
#include <string>
#include <vector>

namespace hydroid::quality {

struct UnidentifiableDirection {
  double singular_value_ratio = 0.0;  ///< sigma_k / sigma_max of the column-normalised Jacobian
  std::string direction;              ///< " +0.71*valve.pole_1 -0.71*valve.pole_2"
};

/// `jacobian` (residuals x parameters), `names` one per column.
std::vector<UnidentifiableDirection> unidentifiable_directions(Eigen::MatrixXd jacobian,
                                                               const std::vector<std::string>& names,
                                                               double ratio = 1e-7);

/// Why a covariance is rank deficient: the directions of the Jacobian of `problem` with respect to
/// `blocks` (the others held), described and joined by "; "; "" when none is found. `names` has one
/// entry per column (the blocks' entries in order).
std::string rank_deficiency(ceres::Problem& problem, const std::vector<double*>& blocks,
                            const std::vector<std::string>& names);

/// "rank-deficient Jacobian (singular value ratio 3.1e-12): the data cannot separate the
/// direction +0.71*a -0.71*b (column-normalised units)", the warning every fit prints.
std::string describe(const UnidentifiableDirection& direction);

}  // namespace hydroid::quality
