#pragma once
// The Ceres problem pieces every fitting core builds the same way: the component fits of the fit
// engine (fit_engine.cc), the system fits' single and multiple shooting (system_fit/
// system_fitter.h) and the frequency-domain stages (frequency/). A parameter block holds scaled
// values z = value / scale (ParameterState::scale), so its bounds are the SI bounds over the scale.

#include <ceres/ceres.h>

#include "ident/fit/fit_config.h"
#include "ident/fit/parameter_state.h"

namespace hydroid::fit {

/// The configuration's loss ("loss": huber | cauchy, scale in sigma units); nullptr for squared.
/// Ownership passes to the problem the residual block is added to.
ceres::LossFunction* make_loss(const LossSpec& loss);

/// `parameter`'s SI bounds on entry `entry` of `block`, in its solver unit (over its scale).
void set_scaled_bounds(ceres::Problem* problem, double* block, int entry, const ParameterState& parameter);

/// Solver options of every fit: trust region, `linear_solver`, `solver`'s iteration limit and
/// tolerances, one thread (fits run in parallel above it: multistart starts, diagnosis candidates),
/// no logging (progress goes through hydroid's own callbacks).
ceres::Solver::Options solver_options(const SolverSpec& solver, ceres::LinearSolverType linear_solver = ceres::DENSE_QR);

}  // namespace hydroid::fit
