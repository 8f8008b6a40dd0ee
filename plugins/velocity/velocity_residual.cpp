#include "velocity_residual.hpp"

#include "kestrel/so3.hpp"

namespace kestrel::velocity {

VelocityResidual::VelocityResidual(const Eigen::Vector3d& z, const Eigen::Vector3d& sigma, bool body_frame)
    : z_(z), W_(sigma.cwiseInverse().asDiagonal()), body_frame_(body_frame) {}

VelocityResidual::VelocityResidual(const Eigen::Vector3d& z, const Eigen::Matrix3d& W, bool body_frame,
                                   const SensorFrame& frame, const Eigen::Vector3d& w_B)
    : z_(z), W_(W), body_frame_(body_frame), R_SB_(frame.R_BS().transpose()),
      lever_velocity_B_(w_B.cross(frame.t_BS)) {}

bool VelocityResidual::Evaluate(const NavState* const* x, double* residual, double* const* J) const {
  const Eigen::Matrix3d R = x[0]->R_WB();
  Eigen::Map<Eigen::Vector3d> res(residual);
  if (body_frame_) {
    const Eigen::Vector3d v_B = R.transpose() * x[0]->v_W;
    res = W_ * (R_SB_ * (v_B + lever_velocity_B_) - z_);
  } else {
    res = W_ * (x[0]->v_W + R * lever_velocity_B_ - z_);
  }
  if (J && J[0]) {
    Eigen::Map<Eigen::Matrix<double, 3, NavState::kTangentDim, Eigen::RowMajor>> j(J[0]);
    j.setZero();
    if (body_frame_) {
      // (R Exp(d))^T v = Exp(-d) R^T v ~ R^T v + [R^T v]x d
      j.block<3, 3>(0, NavState::kPhi) = W_ * R_SB_ * so3::Skew(R.transpose() * x[0]->v_W);
      j.block<3, 3>(0, NavState::kV) = W_ * R_SB_ * R.transpose();
    } else {
      // R Exp(d) u ~ R u - R [u]x d
      j.block<3, 3>(0, NavState::kPhi) = -W_ * R * so3::Skew(lever_velocity_B_);
      j.block<3, 3>(0, NavState::kV) = W_;
    }
  }
  return true;
}

}  // namespace kestrel::velocity
