// Batch smoother: every state of the run in one sparse Ceres problem.
#pragma once

#include <ceres/problem.h>
#include <ceres/solver.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "estimation/solve_report.hpp"
#include "graph/graph.hpp"
#include "graph/right_quaternion_manifold.hpp"
#include "kestrel/params.hpp"

namespace kestrel {

class BatchSmoother {
 public:
  /// `solver`: validated SolverSchema() values.
  explicit BatchSmoother(const Params& solver);

  /// Asked after each iteration (its number, the cost): true ends the solve there.
  using StopFn = std::function<bool(int iteration, double cost)>;

  /// Builds the problem from every factor of `graph` not rejected and solves
  /// it; `stop` (optional) may end it early, with a usable estimate.
  SolveReport Solve(Graph& graph, const StopFn& stop = nullptr);

  /// Marginal standard deviations of every variable state's tangent (15 per
  /// state, NaN where a block is constant) after Solve. Empty with a message
  /// when Ceres cannot compute them (rank-deficient problem).
  /// `variable_sigmas` (nullptr: not wanted) receives each variable's 1-sigma per
  /// tangent axis (empty for a fixed one or one no factor uses).
  std::vector<std::vector<NavState::Tangent>> MarginalSigmas(Graph& graph, std::string* error,
                                                             std::vector<std::vector<double>>* variable_sigmas = nullptr);

 private:
  void Build(Graph& graph);
  ceres::Solver::Options options_;
  std::unique_ptr<ceres::Problem> problem_;
  RightQuaternionManifold manifold_;
};

}  // namespace kestrel
