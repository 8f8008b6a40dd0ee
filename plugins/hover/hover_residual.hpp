// Hover (zero velocity in the world frame, docs/math.md): r = v_W / sigma_h,
// so that the cost is sum_k v_k^2 / sigma_k^2 (the study's ||v_i||^2 / sigma^2).
#pragma once

#include <Eigen/Core>

#include "kestrel/state_residual.hpp"

namespace kestrel::hover {

class HoverResidual final : public StateResidual {
 public:
  explicit HoverResidual(const Eigen::Vector3d& sigma) : inv_sigma_(sigma.cwiseInverse()) {}
  int Dimension() const override { return 3; }
  int NumStates() const override { return 1; }
  bool Evaluate(const NavState* const* x, double* residual, double* const* J) const override {
    Eigen::Map<Eigen::Vector3d> res(residual);
    res = inv_sigma_.cwiseProduct(x[0]->v_W);
    if (J && J[0]) {
      Eigen::Map<Eigen::Matrix<double, 3, NavState::kTangentDim, Eigen::RowMajor>> j(J[0]);
      j.setZero();
      j.block<3, 3>(0, NavState::kV) = inv_sigma_.asDiagonal().toDenseMatrix();
    }
    return true;
  }

 private:
  Eigen::Vector3d inv_sigma_;
};

}  // namespace kestrel::hover
