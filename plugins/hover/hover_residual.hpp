// Hover (zero velocity in the world frame, ../MATH.md): r = v_W / sigma_h,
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

/// The hover flag as a piecewise-constant signal: each sample holds from its
/// stamp until the next one (or for at most `max_age` when no sample follows).
class HoverSignal {
 public:
  HoverSignal(kestrel::Time settle, kestrel::Time max_age) : settle_(settle), max_age_(max_age) {}
  /// A new sample; stamps must not decrease.
  void Add(kestrel::Time stamp, bool hovering);
  /// True when the signal reports hover at t, has for at least `settle`, and
  /// its last sample is at most `max_age` old. Valid for t >= the last sample.
  bool Hovering(kestrel::Time t) const;

 private:
  kestrel::Time settle_, max_age_;
  bool have_ = false, hovering_ = false;
  kestrel::Time last_ = 0, since_ = 0;
};

}  // namespace kestrel::hover
