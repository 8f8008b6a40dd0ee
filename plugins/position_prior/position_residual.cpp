#include "position_residual.hpp"

#include "kestrel/so3.hpp"

namespace kestrel::position_prior {

PositionResidual::PositionResidual(const Eigen::Vector3d& z_W, const Eigen::Vector3d& l_B,
                                   const Eigen::Vector3d& sigma)
    : z_(z_W), l_B_(l_B), W_(sigma.cwiseInverse().asDiagonal()) {}

PositionResidual PositionResidual::Relative(const Eigen::Vector3d& z, const Eigen::Vector3d& l_B,
                                            const Eigen::Vector3d& sigma, bool in_b_frame) {
  PositionResidual r(z, l_B, sigma);
  r.relative_ = true;
  r.in_b_frame_ = in_b_frame;
  return r;
}

bool PositionResidual::Evaluate(const NavState* const* x, double* residual, double* const* J) const {
  using RowJ = Eigen::Matrix<double, 3, NavState::kTangentDim, Eigen::RowMajor>;
  const Eigen::Matrix3d Ra = x[0]->R_WB();
  const Eigen::Vector3d pa = x[0]->p_W + Ra * l_B_;
  Eigen::Vector3d w = pa;
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  if (relative_) {
    w = pa - x[1]->p_W;
    if (in_b_frame_) F = x[1]->R_WB().transpose();
  }
  const Eigen::Vector3d e = F * w;
  const Eigen::Matrix3d& S = W_;
  Eigen::Map<Eigen::Vector3d> res(residual);
  res = S * (e - z_);
  if (!J) return true;
  if (J[0]) {
    Eigen::Map<RowJ> j(J[0]);
    j.setZero();
    // d(R Exp(d) l)/dd = -R [l]x
    j.block<3, 3>(0, NavState::kPhi) = -(S * (F * Ra * so3::Skew(l_B_)));
    j.block<3, 3>(0, NavState::kP) = S * F;
  }
  if (relative_ && J[1]) {
    Eigen::Map<RowJ> j(J[1]);
    j.setZero();
    // (R_b Exp(d))^T w = Exp(-d) R_b^T w ~ e + [e]x d
    if (in_b_frame_) j.block<3, 3>(0, NavState::kPhi) = S * so3::Skew(e);
    j.block<3, 3>(0, NavState::kP) = -(S * F);
  }
  return true;
}

bool TimeOffsetPositionResidual::Evaluate(const NavState* const* states, const double* const* variables,
                                          double* residual, double* const* jacobians,
                                          double* const* variable_jacobians) const {
  if (!position_.Evaluate(states, residual, jacobians)) return false;
  const double dt = variables[0][0];
  const Eigen::Matrix3d& W = position_.SqrtInformation();
  Eigen::Map<Eigen::Vector3d> r(residual);
  r += W * states[0]->v_W * dt;
  if (jacobians && jacobians[0]) {
    Eigen::Map<Eigen::Matrix<double, 3, NavState::kTangentDim, Eigen::RowMajor>> J(jacobians[0]);
    J.block<3, 3>(0, NavState::kV) += W * dt;
  }
  if (variable_jacobians && variable_jacobians[0]) {
    Eigen::Map<Eigen::Vector3d> J_dt(variable_jacobians[0]);
    J_dt = W * states[0]->v_W;
  }
  return true;
}

Eigen::Matrix3d PositionResidual::LeverArmJacobian(const NavState* const* x) const {
  const Eigen::Matrix3d F = relative_ && in_b_frame_ ? Eigen::Matrix3d(x[1]->R_WB().transpose()) : Eigen::Matrix3d::Identity();
  return W_ * F * x[0]->R_WB();
}

bool LeverArmPositionResidual::Evaluate(const NavState* const* states, const double* const* variables,
                                        double* residual, double* const* jacobians,
                                        double* const* variable_jacobians) const {
  const PositionResidual at = position_.WithLeverArm(Eigen::Map<const Eigen::Vector3d>(variables[0]));
  if (!at.Evaluate(states, residual, jacobians)) return false;
  if (variable_jacobians && variable_jacobians[0]) {
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> J(variable_jacobians[0]);
    J = at.LeverArmJacobian(states);
  }
  return true;
}

}  // namespace kestrel::position_prior
