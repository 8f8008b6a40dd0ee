#include "graph/state_cost.hpp"

#include <Eigen/Core>

#include "graph/right_quaternion_manifold.hpp"
#include "graph/state_blocks.hpp"

namespace kestrel {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

StateCost::StateCost(std::shared_ptr<const StateResidual> residual, std::vector<Slot> slots)
    : residual_(std::move(residual)), slots_(std::move(slots)) {
  set_num_residuals(residual_->Dimension());
  for (std::size_t k = 0; k < slots_.size(); ++k)
    for (int size : StateBlocks::kAmbientSizes) mutable_parameter_block_sizes()->push_back(size);
}

bool StateCost::Evaluate(double const* const* parameters, double* residuals,
                         double** jacobians) const {
  const int n = static_cast<int>(slots_.size());
  const int rows = residual_->Dimension();
  constexpr int D = NavState::kTangentDim;
  std::vector<NavState> base(n), at(n);
  std::vector<NavState::Jacobian> J_pred(n);
  std::vector<const NavState*> ptrs(n);
  const bool want = jacobians != nullptr;
  for (int k = 0; k < n; ++k) {
    base[k] = StateBlocks::FromBlocks(parameters + StateBlocks::kNumBlocks * k);
    if (slots_[k].predictor) {
      if (!slots_[k].predictor->Predict(base[k], &at[k], want ? J_pred[k].data() : nullptr))
        return false;
    } else {
      at[k] = base[k];
    }
    ptrs[k] = &at[k];
  }
  if (!want) return residual_->Evaluate(ptrs.data(), residuals, nullptr);

  std::vector<RowMat> J_tan(n);
  std::vector<double*> J_ptrs(n, nullptr);
  for (int k = 0; k < n; ++k) {
    bool any = false;
    for (int b = 0; b < StateBlocks::kNumBlocks; ++b)
      any = any || jacobians[StateBlocks::kNumBlocks * k + b] != nullptr;
    if (any) {
      J_tan[k].setZero(rows, D);
      J_ptrs[k] = J_tan[k].data();
    }
  }
  if (!residual_->Evaluate(ptrs.data(), residuals, J_ptrs.data())) return false;

  for (int k = 0; k < n; ++k) {
    if (!J_ptrs[k]) continue;
    RowMat J = slots_[k].predictor ? RowMat(J_tan[k] * J_pred[k]) : J_tan[k];
    for (int b = 0; b < StateBlocks::kNumBlocks; ++b) {
      double* out = jacobians[StateBlocks::kNumBlocks * k + b];
      if (!out) continue;
      if (b == 0) {
        Eigen::Map<RowMat> Jq(out, rows, 4);
        Jq = J.leftCols<3>() * TangentLift(base[k].q_WB);
      } else {
        Eigen::Map<RowMat> Jb(out, rows, 3);
        Jb = J.middleCols<3>(3 * b);
      }
    }
  }
  return true;
}

}  // namespace kestrel
