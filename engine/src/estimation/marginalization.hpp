// Marginalisation for the fixed-lag smoother (docs/math.md, "Marginalisation"):
// linearise the factors that touch the variables to remove, take the Schur
// complement, and keep the result as a dense Gaussian prior on the variables
// those factors also touch, fixed at its linearisation point.
//
// Everything here works on Ceres parameter blocks (addresses) and tangent
// spaces; it knows neither states nor sensors.
#pragma once

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <vector>

#include "graph/tangent_cost.hpp"

namespace kestrel {

/// One parameter block as the linearisation sees it.
struct BlockInfo {
  double* data = nullptr;
  int ambient = 0;          ///< size of the block in memory
  int tangent = 0;          ///< 0: held constant (no columns)
  bool quaternion = false;  ///< right-perturbed unit quaternion (4 ambient, 3 tangent), x y z w
  /// Shared by many terms (a variable beyond the states): the window solver orders
  /// its columns last, which keeps the factorisation of a chain of states banded.
  bool shared = false;
};

/// A residual block to linearise: a Ceres cost on `blocks` with an optional loss.
struct LinearTerm {
  const ceres::CostFunction* cost = nullptr;
  const ceres::LossFunction* loss = nullptr;
  std::vector<double*> blocks;
};

/// A linearised term: r + sum_k J_k dx_k, with the loss folded in as Ceres
/// does it (the "corrector": J^T J and J^T r are the robustified Gauss-Newton
/// terms at the current residual).
/// Reused between calls, a LinearizedTerm keeps its storage: linearising
/// allocates nothing once it has held its largest term.
struct LinearizedTerm {
  using Jacobian = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::VectorXd r;
  std::vector<Jacobian> J;  ///< per block of the term: rows x tangent (empty when constant)
  double cost = 0;          ///< 0.5 rho(|r|^2) of the residual before the corrector
};

/// Evaluates `term` at the blocks' current values, `infos` holding the
/// BlockInfo of each of its blocks. Costs that are TangentCosts
/// (graph/tangent_cost.hpp) give their tangent Jacobians directly; others go
/// through their ambient Jacobians and the blocks' PlusJacobian. false when the
/// cost cannot be evaluated there.
bool Linearize(const LinearTerm& term, const BlockInfo* infos, LinearizedTerm* out);
/// The same with `term.cost` as a TangentCost given (nullptr: it is not one), for
/// callers that linearise a term many times: the cross-cast costs about as much
/// as a small residual.
bool Linearize(const LinearTerm& term, const BlockInfo* infos, const TangentCost* tangent_cost,
               LinearizedTerm* out);
/// The same, looking each block up with `info`.
bool Linearize(const LinearTerm& term, const std::function<BlockInfo(double*)>& info, LinearizedTerm* out);

/// r = S * (x [-] x_bar) + r0 on its blocks, where [-] is the tangent
/// difference (Log(q_bar^-1 q) for quaternions). S and r0 are constant; the
/// Jacobian is the exact derivative of this residual (x_bar never moves).
class MarginalPrior final : public ceres::CostFunction, public TangentCost {
 public:
  MarginalPrior(std::vector<BlockInfo> blocks, Eigen::MatrixXd S, Eigen::VectorXd r0);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  bool EvaluateTangent(double const* const* parameters, double* residuals,
                       double** jacobians) const override;

  const std::vector<BlockInfo>& blocks() const { return blocks_; }
  std::vector<double*> BlockPointers() const;
  const Eigen::MatrixXd& S() const { return S_; }
  const Eigen::VectorXd& r0() const { return r0_; }

 private:
  bool EvaluateImpl(double const* const* parameters, double* residuals, double** jacobians,
                    bool tangent) const;

  std::vector<BlockInfo> blocks_;
  std::vector<Eigen::VectorXd> x_bar_;
  std::vector<int> offsets_;  ///< first tangent column of each block
  Eigen::MatrixXd S_;
  Eigen::VectorXd r0_;
};

struct MarginalizationResult {
  std::unique_ptr<MarginalPrior> prior;  ///< nullptr when nothing is kept
  int marginalized_dims = 0;
  int kept_dims = 0;
  int rank = 0;             ///< rank of the kept information
  int dropped_terms = 0;    ///< terms that could not be evaluated (left out)
};

/// Linearises `terms`, removes every block in `remove` by the Schur complement
/// (H_MM inverted on its range: directions the factors do not constrain are
/// clipped, eigenvalues below `rel_eps` of the largest) and returns a prior on
/// the other non-constant blocks the terms touch.
MarginalizationResult Marginalize(const std::vector<LinearTerm>& terms, const std::vector<double*>& remove,
                                  const std::function<BlockInfo(double*)>& info, double rel_eps = 1e-12);

}  // namespace kestrel
