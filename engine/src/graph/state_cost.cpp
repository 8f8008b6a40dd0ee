#include "graph/state_cost.hpp"

#include <Eigen/Core>

#include "graph/right_quaternion_manifold.hpp"
#include "graph/state_blocks.hpp"

namespace kestrel {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

StateCost::StateCost(std::shared_ptr<const StateResidual> residual, std::vector<Slot> slots)
    : residual_(std::move(residual)), slots_(std::move(slots)) {
  set_num_residuals(residual_->Dimension());
  for (int k = 0; k < NumBases(); ++k)
    for (int size : StateBlocks::kAmbientSizes) mutable_parameter_block_sizes()->push_back(size);
}

int StateCost::NumBases() const {
  int n = 0;
  for (const auto& s : slots_) n += s.bases;
  return n;
}

bool StateCost::Evaluate(double const* const* parameters, double* residuals,
                         double** jacobians) const {
  const int n = static_cast<int>(slots_.size());
  const int nb = NumBases();
  const int rows = residual_->Dimension();
  constexpr int D = NavState::kTangentDim;
  constexpr int B = StateBlocks::kNumBlocks;
  std::vector<NavState> base(nb), at(n);
  // d(slot state)/d(base state), per base state (identity when plain).
  std::vector<NavState::Jacobian> J_slot_base(nb);
  std::vector<int> first_base(n);
  std::vector<const NavState*> ptrs(n);
  const bool want = jacobians != nullptr;
  for (int b = 0; b < nb; ++b) base[b] = StateBlocks::FromBlocks(parameters + B * b);
  for (int k = 0, b = 0; k < n; b += slots_[k].bases, ++k) {
    first_base[k] = b;
    const Slot& slot = slots_[k];
    if (slot.bases == 2) {
      const double a = slot.alpha;
      const NavState& x0 = base[b];
      const NavState& x1 = base[b + 1];
      at[k] = a < 0.5 ? x0 : x1;
      at[k].p_W = (1 - a) * x0.p_W + a * x1.p_W;
      at[k].v_W = (1 - a) * x0.v_W + a * x1.v_W;
      at[k].ba = (1 - a) * x0.ba + a * x1.ba;
      at[k].bg = (1 - a) * x0.bg + a * x1.bg;
      if (want) {
        J_slot_base[b].setIdentity();
        J_slot_base[b] *= 1 - a;
        J_slot_base[b + 1].setIdentity();
        J_slot_base[b + 1] *= a;
        J_slot_base[b].block<3, 3>(0, 0) = (a < 0.5 ? 1.0 : 0.0) * Eigen::Matrix3d::Identity();
        J_slot_base[b + 1].block<3, 3>(0, 0) = (a < 0.5 ? 0.0 : 1.0) * Eigen::Matrix3d::Identity();
      }
    } else if (slot.predictor) {
      if (!slot.predictor->Predict(base[b], &at[k], want ? J_slot_base[b].data() : nullptr)) return false;
    } else {
      at[k] = base[b];
      if (want) J_slot_base[b].setIdentity();
    }
    ptrs[k] = &at[k];
  }
  if (!want) return residual_->Evaluate(ptrs.data(), residuals, nullptr);

  std::vector<RowMat> J_tan(n);
  std::vector<double*> J_ptrs(n, nullptr);
  for (int k = 0; k < n; ++k) {
    bool any = false;
    for (int b = first_base[k]; b < first_base[k] + slots_[k].bases; ++b)
      for (int j = 0; j < B; ++j) any = any || jacobians[B * b + j] != nullptr;
    if (any) {
      J_tan[k].setZero(rows, D);
      J_ptrs[k] = J_tan[k].data();
    }
  }
  if (!residual_->Evaluate(ptrs.data(), residuals, J_ptrs.data())) return false;

  for (int k = 0; k < n; ++k) {
    for (int b = first_base[k]; b < first_base[k] + slots_[k].bases; ++b) {
      const bool any = [&] {
        for (int j = 0; j < B; ++j)
          if (jacobians[B * b + j]) return true;
        return false;
      }();
      if (!any) continue;
      if (!J_ptrs[k]) {  // the residual was not asked: zero
        for (int j = 0; j < B; ++j)
          if (double* out = jacobians[B * b + j])
            Eigen::Map<RowMat>(out, rows, StateBlocks::kAmbientSizes[j]).setZero();
        continue;
      }
      const RowMat J = J_tan[k] * J_slot_base[b];
      for (int j = 0; j < B; ++j) {
        double* out = jacobians[B * b + j];
        if (!out) continue;
        if (j == 0) {
          Eigen::Map<RowMat> Jq(out, rows, 4);
          Jq = J.leftCols<3>() * TangentLift(base[b].q_WB);
        } else {
          Eigen::Map<RowMat> Jb(out, rows, 3);
          Jb = J.middleCols<3>(3 * j);
        }
      }
    }
  }
  return true;
}

}  // namespace kestrel
