// Levenberg-Marquardt on a small sparse problem given as linearisable terms
// (marginalization.hpp): the fixed-lag smoother's window. It solves in the
// tangent space of each block with the same damping rule as Ceres' LM
// (diagonal of J^T J clamped to [1e-6, 1e32], divided by the trust-region
// radius), but keeps no Ceres program: each update costs the evaluations and
// one sparse LDL^T per iteration, not a problem set-up (docs/performance.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <functional>
#include <vector>

#include "estimation/marginalization.hpp"
#include "estimation/solve_report.hpp"

namespace kestrel {

struct WindowSolverOptions {
  int max_iterations = 10;
  double max_time_s = 0;  ///< 0: no limit
  double function_tolerance = 1e-8;
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-10;
  double initial_trust_region_radius = 1e12;
};

/// Minimises 0.5 * sum rho(|r|^2) over the non-constant blocks (`info`
/// tangent > 0, every one of tangent size 3) of `terms`, in place.
/// Termination strings as Ceres' ("CONVERGENCE", "NO_CONVERGENCE", "FAILURE").
/// Keeps its workspace between solves (one per smoother).
class WindowSolver {
 public:
  SolveReport Solve(const std::vector<LinearTerm>& terms, const std::function<BlockInfo(double*)>& info,
                    const WindowSolverOptions& options);

 private:
  std::vector<Eigen::Matrix3d> blocks_;         ///< lower-triangle 3x3 blocks of J^T J
  std::vector<std::pair<int, int>> block_at_;  ///< their (row, column) block indices
  std::vector<Eigen::Triplet<double>> triplets_;
  std::vector<int> value_at_;  ///< per stored lower-triangle entry of blocks_: its index in H_'s values
  Eigen::SparseMatrix<double> H_, A_;  ///< J^T J (lower), and its damped copy
  /// Columns in the terms' order, which is time order in a window: banded, so
  /// no fill-reducing ordering is needed (AMD cost more than the factorisation).
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> ldlt_;
};

/// 0.5 * rho(|r|^2) of one term at the current values; false when it cannot be evaluated.
bool TermCost(const LinearTerm& term, double* cost);

}  // namespace kestrel
