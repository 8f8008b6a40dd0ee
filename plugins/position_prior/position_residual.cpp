#include "position_residual.hpp"

#include "kestrel/so3.hpp"

namespace kestrel::position_prior {

PositionResidual::PositionResidual(const Eigen::Vector3d& z_W, const Eigen::Vector3d& l_B,
                                   const Eigen::Vector3d& sigma)
    : z_W_(z_W), l_B_(l_B), inv_sigma_(sigma.cwiseInverse()) {}

bool PositionResidual::Evaluate(const NavState* const* states, double* residual,
                                double* const* jacobians) const {
  const NavState& x = *states[0];
  const Eigen::Matrix3d R = x.R_WB();
  Eigen::Map<Eigen::Vector3d> r(residual);
  r = inv_sigma_.asDiagonal() * (x.p_W + R * l_B_ - z_W_);
  if (jacobians && jacobians[0]) {
    Eigen::Map<Eigen::Matrix<double, 3, NavState::kTangentDim, Eigen::RowMajor>> J(jacobians[0]);
    J.setZero();
    // d(R Exp(d) l)/dd = -R [l]x
    J.block<3, 3>(0, NavState::kPhi) = -(inv_sigma_.asDiagonal() * (R * so3::Skew(l_B_)));
    J.block<3, 3>(0, NavState::kP) = inv_sigma_.asDiagonal().toDenseMatrix();
  }
  return true;
}

}  // namespace kestrel::position_prior
