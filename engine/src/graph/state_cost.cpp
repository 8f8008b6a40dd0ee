#include "graph/state_cost.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "graph/right_quaternion_manifold.hpp"
#include "graph/state_blocks.hpp"
#include "kestrel/variable.hpp"

namespace kestrel {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

StateCost::StateCost(std::shared_ptr<const StateResidual> residual, std::vector<Slot> slots,
                     std::vector<VariableSlot> variables)
    : residual_(std::move(residual)), slots_(std::move(slots)), variables_(std::move(variables)) {
  set_num_residuals(residual_->Dimension());
  for (int k = 0; k < NumBases(); ++k)
    for (int size : StateBlocks::kAmbientSizes) mutable_parameter_block_sizes()->push_back(size);
  for (const auto& v : variables_) mutable_parameter_block_sizes()->push_back(v.ambient);
}

int StateCost::NumBases() const {
  int n = 0;
  for (const auto& s : slots_) n += s.bases;
  return n;
}

bool StateCost::Evaluate(double const* const* parameters, double* residuals,
                         double** jacobians) const {
  return EvaluateImpl(parameters, residuals, jacobians, false);
}

bool StateCost::EvaluateTangent(double const* const* parameters, double* residuals,
                                double** jacobians) const {
  return EvaluateImpl(parameters, residuals, jacobians, true);
}

namespace {

// Per-thread workspace of EvaluateImpl (Ceres may evaluate on several threads):
// grown to the largest factor seen, never shrunk, so that an evaluation
// allocates nothing in steady state.
struct Scratch {
  std::vector<NavState> base, at;
  std::vector<NavState::Jacobian> J_slot_base;  ///< d(slot state)/d(base state)
  std::vector<char> identity;                   ///< J_slot_base is I (not stored)
  std::vector<int> first_base;
  std::vector<const NavState*> ptrs;
  std::vector<double> J_tan;       ///< rows x D per slot, row-major
  std::vector<double*> J_ptrs;
  std::vector<double> J_product;   ///< rows x D
  std::vector<double> J_var;       ///< rows x 3 per rotation variable (ambient Jacobians)
  std::vector<double*> J_var_ptrs;
};

Scratch& ThreadScratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace

bool StateCost::EvaluateImpl(double const* const* parameters, double* residuals,
                             double** jacobians, bool tangent) const {
  const int n = static_cast<int>(slots_.size());
  const int nb = NumBases();
  const int rows = residual_->Dimension();
  constexpr int D = NavState::kTangentDim;
  constexpr int B = StateBlocks::kNumBlocks;
  Scratch& w = ThreadScratch();
  if (static_cast<int>(w.base.size()) < nb) {
    w.base.resize(nb);
    w.J_slot_base.resize(nb);
    w.identity.resize(nb);
  }
  if (static_cast<int>(w.at.size()) < n) {
    w.at.resize(n);
    w.first_base.resize(n);
    w.ptrs.resize(n);
    w.J_ptrs.resize(n);
  }
  NavState* base = w.base.data();
  NavState* at = w.at.data();
  NavState::Jacobian* J_slot_base = w.J_slot_base.data();
  char* identity = w.identity.data();
  int* first_base = w.first_base.data();
  const bool want = jacobians != nullptr;
  for (int b = 0; b < nb; ++b) base[b] = StateBlocks::FromBlocks(parameters + B * b);
  for (int k = 0, b = 0; k < n; b += slots_[k].bases, ++k) {
    first_base[k] = b;
    const Slot& slot = slots_[k];
    identity[b] = 0;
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
        identity[b + 1] = 0;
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
      identity[b] = 1;
    }
    w.ptrs[k] = &at[k];
  }
  const int nv = static_cast<int>(variables_.size());
  const double* const* var_values = parameters + B * nb;
  auto evaluate = [&](double* const* J_states, double* const* J_vars) {
    if (nv == 0) return residual_->Evaluate(w.ptrs.data(), residuals, J_states);
    return static_cast<const VariableResidual&>(*residual_).Evaluate(w.ptrs.data(), var_values, residuals, J_states,
                                                                      J_vars);
  };
  if (!want) return evaluate(nullptr, nullptr);

  auto base_wanted = [&](int b) {
    for (int j = 0; j < B; ++j)
      if (jacobians[B * b + j]) return true;
    return false;
  };
  const std::size_t slot_size = static_cast<std::size_t>(rows) * D;
  if (w.J_tan.size() < slot_size * n) w.J_tan.resize(slot_size * n);
  if (w.J_product.size() < slot_size) w.J_product.resize(slot_size);
  for (int k = 0; k < n; ++k) {
    bool any = false;
    for (int b = first_base[k]; b < first_base[k] + slots_[k].bases; ++b) any = any || base_wanted(b);
    w.J_ptrs[k] = nullptr;
    if (any) {
      w.J_ptrs[k] = w.J_tan.data() + slot_size * k;
      std::fill(w.J_ptrs[k], w.J_ptrs[k] + slot_size, 0.0);
    }
  }
  // Variable Jacobians: a vector's straight into its block; a rotation's tangent one
  // into the workspace, then lifted to the quaternion's 4 columns (unless tangent).
  if (static_cast<int>(w.J_var_ptrs.size()) < nv) w.J_var_ptrs.resize(nv);
  if (w.J_var.size() < static_cast<std::size_t>(rows) * 3 * nv) w.J_var.resize(static_cast<std::size_t>(rows) * 3 * nv);
  for (int k = 0; k < nv; ++k) {
    double* out = jacobians[B * nb + k];
    w.J_var_ptrs[k] = out && variables_[k].rotation && !tangent ? w.J_var.data() + static_cast<std::size_t>(rows) * 3 * k
                                                                : out;
  }
  if (!evaluate(w.J_ptrs.data(), nv ? w.J_var_ptrs.data() : nullptr)) return false;
  for (int k = 0; k < nv; ++k) {
    double* out = jacobians[B * nb + k];
    if (!out || !variables_[k].rotation || tangent) continue;
    const double* q = var_values[k];
    Eigen::Map<RowMat>(out, rows, 4).noalias() =
        Eigen::Map<const RowMat>(w.J_var_ptrs[k], rows, 3) * TangentLift(Eigen::Quaterniond(q[3], q[0], q[1], q[2]));
  }

  for (int k = 0; k < n; ++k) {
    for (int b = first_base[k]; b < first_base[k] + slots_[k].bases; ++b) {
      if (!base_wanted(b)) continue;
      if (!w.J_ptrs[k]) {  // the residual was not asked: zero
        for (int j = 0; j < B; ++j)
          if (double* out = jacobians[B * b + j])
            Eigen::Map<RowMat>(out, rows, tangent ? 3 : StateBlocks::kAmbientSizes[j]).setZero();
        continue;
      }
      using RowsByD = Eigen::Matrix<double, Eigen::Dynamic, D, Eigen::RowMajor>;
      const Eigen::Map<const RowsByD> J_k(w.J_ptrs[k], rows, D);
      Eigen::Map<RowsByD> J(identity[b] ? w.J_ptrs[k] : w.J_product.data(), rows, D);
      // A few rows by 15 x 15: the coefficient-based product, not a GEMM.
      if (!identity[b]) J.noalias() = J_k.lazyProduct(J_slot_base[b]);
      for (int j = 0; j < B; ++j) {
        double* out = jacobians[B * b + j];
        if (!out) continue;
        if (j == 0 && !tangent) {
          Eigen::Map<RowMat> Jq(out, rows, 4);
          Jq.noalias() = J.leftCols<3>() * TangentLift(base[b].q_WB);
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
