// Levenberg-Marquardt on a small sparse problem given as linearisable terms
// (marginalization.hpp): the fixed-lag smoother's window. It solves in the
// tangent space of each block with the same damping rule as Ceres' LM
// (diagonal of J^T J clamped to [1e-6, 1e32], divided by the trust-region
// radius) and the same termination tests (function and parameter tolerance on
// every evaluated step, taken or not), but keeps no Ceres program: each update costs the evaluations and
// one banded LDL^T per iteration (envelope_cholesky.hpp), not a problem set-up
// (docs/performance.md).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "estimation/envelope_cholesky.hpp"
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
  struct Column {
    BlockInfo info;  ///< the block of columns 3c..3c+2, c its index
    int saved = 0;   ///< first entry of its values in saved_
  };
  /// Block address -> column: open addressing, no allocation per entry.
  class BlockIndex {
   public:
    void Reset(std::size_t expected);
    /// The entry of `block`, inserted (value unset) when new.
    int* Find(const double* block, bool* inserted);

   private:
    std::vector<std::pair<const double*, int>> slots_;
  };
  static constexpr int kPending = -2;  ///< a shared block seen before its pass

  // Per solve, kept for their storage.
  BlockIndex index_;
  std::vector<Column> cols_;
  std::vector<std::size_t> term_start_;  ///< term t's blocks: [term_start_[t], term_start_[t + 1])
  std::vector<int> term_cols_;           ///< per block of each term: its column, -1 when constant
  std::vector<BlockInfo> term_infos_;
  std::vector<const TangentCost*> tangent_costs_;
  std::vector<int> block_first_;
  std::vector<double> saved_;  ///< the values before a trial step
  /// Linearisation workspaces by term shape (a hash of the residual and tangent
  /// sizes: a collision costs an allocation, never a wrong result).
  std::unordered_map<std::uint64_t, LinearizedTerm> workspaces_;
  std::vector<LinearizedTerm*> term_workspace_;  ///< per term of the solve
  std::vector<char> nonzero_;
  /// Columns in the terms' order, which is time order in a window: J^T J is a
  /// band, held and factorised by its block envelope (no fill outside it).
  BlockEnvelopeMatrix H_, A_;  ///< J^T J (lower), and its damped copy, factorised in place
};

/// 0.5 * rho(|r|^2) of one term at the current values; false when it cannot be evaluated.
bool TermCost(const LinearTerm& term, double* cost);

}  // namespace kestrel
