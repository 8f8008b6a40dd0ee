#include "velocity_residual.hpp"

#include "kestrel/so3.hpp"

namespace kestrel::velocity {

VelocityResidual::VelocityResidual(const Eigen::Vector3d& z, const Eigen::Vector3d& sigma, bool body_frame)
    : z_(z), inv_sigma_(sigma.cwiseInverse()), body_frame_(body_frame) {}

bool VelocityResidual::Evaluate(const NavState* const* x, double* residual, double* const* J) const {
  const Eigen::Matrix3d R = x[0]->R_WB();
  const Eigen::Vector3d v = body_frame_ ? Eigen::Vector3d(R.transpose() * x[0]->v_W) : x[0]->v_W;
  Eigen::Map<Eigen::Vector3d> res(residual);
    res = inv_sigma_.asDiagonal() * (v - z_);
  if (J && J[0]) {
    Eigen::Map<Eigen::Matrix<double, 3, NavState::kTangentDim, Eigen::RowMajor>> j(J[0]);
    j.setZero();
    if (body_frame_) {
      // (R Exp(d))^T v = Exp(-d) R^T v ~ R^T v + [R^T v]x d
      j.block<3, 3>(0, NavState::kPhi) = inv_sigma_.asDiagonal() * so3::Skew(v);
      j.block<3, 3>(0, NavState::kV) = inv_sigma_.asDiagonal() * R.transpose();
    } else {
      j.block<3, 3>(0, NavState::kV) = inv_sigma_.asDiagonal().toDenseMatrix();
    }
  }
  return true;
}

}  // namespace kestrel::velocity
