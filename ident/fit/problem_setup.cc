#include "ident/fit/problem_setup.h"

namespace hydroid::fit {

ceres::LossFunction* make_loss(const LossSpec& loss) {
  switch (loss.kind) {
    case LossKind::kHuber:
      return new ceres::HuberLoss(loss.scale);
    case LossKind::kCauchy:
      return new ceres::CauchyLoss(loss.scale);
    case LossKind::kSquared:
      break;
  }
  return nullptr;
}

void set_scaled_bounds(ceres::Problem* problem, double* block, int entry, const ParameterState& parameter) {
  problem->SetParameterLowerBound(block, entry, parameter.lower / parameter.scale);
  problem->SetParameterUpperBound(block, entry, parameter.upper / parameter.scale);
}

ceres::Solver::Options solver_options(const SolverSpec& solver, ceres::LinearSolverType linear_solver) {
  ceres::Solver::Options o;
  o.linear_solver_type = linear_solver;
  o.max_num_iterations = solver.max_iterations;
  o.function_tolerance = solver.function_tolerance;
  o.gradient_tolerance = solver.gradient_tolerance;
  o.parameter_tolerance = solver.parameter_tolerance;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  return o;
}

}  // namespace hydroid::fit
