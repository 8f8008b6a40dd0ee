// Batch smoother: every state of the run in one sparse Ceres problem.
#pragma once

#include <ceres/problem.h>
#include <ceres/solver.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "graph/graph.hpp"
#include "graph/right_quaternion_manifold.hpp"
#include "kestrel/params.hpp"

namespace kestrel {

struct SolveReport {
  int iterations = 0;
  double initial_cost = 0;
  double final_cost = 0;
  bool usable = false;
  std::string termination;  ///< Ceres' termination type
  std::string message;      ///< Ceres' message
  double seconds = 0;
};

class BatchSmoother {
 public:
  /// `solver`: validated SolverSchema() values.
  explicit BatchSmoother(const Params& solver);

  /// Builds the problem from every factor of `graph` not rejected and solves it.
  SolveReport Solve(Graph& graph);

  /// What a subset solve does with a state.
  enum class Role { kVariable, kConstant, kExcluded };
  using RoleOf = std::function<Role(const StateRef&)>;

  /// Solves only the variable states: the factors that touch at least one of
  /// them and no excluded state, with their constant states held. At most
  /// `max_iterations`. (Incremental initialisation.)
  SolveReport SolveSubset(Graph& graph, const RoleOf& role, int max_iterations);

  /// Marginal standard deviations of every variable state's tangent (15 per
  /// state, NaN where a block is constant) after Solve. Empty with a message
  /// when Ceres cannot compute them (rank-deficient problem).
  std::vector<std::vector<NavState::Tangent>> MarginalSigmas(Graph& graph, std::string* error);

 private:
  void Build(Graph& graph, const RoleOf* role = nullptr);
  SolveReport Run(const ceres::Solver::Options& options);
  ceres::Solver::Options options_;
  std::unique_ptr<ceres::Problem> problem_;
  RightQuaternionManifold manifold_;
};

}  // namespace kestrel
