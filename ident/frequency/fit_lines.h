#pragma once
// The measured lines a frequency fit uses and what every stage's fit shares: selection by band and
// coherence with each line's 1σ (frf_fit.h, "Weighting"), the chi-square cost, the solver settings
// and the covariance. Private to ident/frequency (namespace detail).

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "ident/frequency/frf.h"
#include "ident/frequency/frf_fit.h"

namespace hydroid::frequency::detail {

struct Line {
  double w;                  ///< [rad/s]
  std::complex<double> h;    ///< measured response
  double sigma;              ///< relative 1σ (floored)
};

/// The lines of `frf` inside the band with enough coherence, each with its relative 1σ. Empty (and
/// `why` set) if fewer than 4 remain.
std::vector<Line> select_lines(const Frf& frf, const FitOptions& o, std::string* why);

/// 0.5 sum |(model - h)/(|h| sigma)|^2.
double weighted_cost(const std::vector<Line>& lines, const std::vector<std::complex<double>>& model);

std::vector<std::complex<double>> measured_of(const std::vector<Line>& lines);

/// Levenberg-Marquardt, dense QR, tight tolerances, silent.
ceres::Solver::Options solver_options(const FitOptions& o);

/// Covariance of one parameter block at the solution: (J^T J)^-1, the residuals being already
/// divided by their 1σ. Bounds are ignored (none is active at an interior optimum). nullopt if the
/// Jacobian is rank deficient (reciprocal condition number below Ceres' 1e-14): a stage reports
/// that as not identified rather than taking a pseudo-inverse.
std::optional<Eigen::MatrixXd> covariance_matrix(ceres::Problem& problem, double* block, int size);

}  // namespace hydroid::frequency::detail
