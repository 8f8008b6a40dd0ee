// What one solve reports, and the Ceres options every estimator builds from
// the pipeline's `estimator.solver` values.
#pragma once

#include <ceres/solver.h>

#include <string>

#include "kestrel/params.hpp"

namespace kestrel {

struct SolveReport {
  int iterations = 0;
  double initial_cost = 0;
  double final_cost = 0;
  bool usable = false;
  std::string termination;  ///< Ceres' termination type ("" when nothing was solved)
  std::string message;      ///< Ceres' message
  double seconds = 0;
  bool empty = false;       ///< nothing to solve (no residual blocks)
};

/// Ceres options from validated SolverSchema() values.
ceres::Solver::Options CeresOptions(const Params& solver);

/// Runs Ceres on `problem` and reports.
SolveReport RunSolver(const ceres::Solver::Options& options, ceres::Problem* problem);

}  // namespace kestrel
