#include "orientation_residual.hpp"

#include "kestrel/so3.hpp"

namespace kestrel::orientation_prior {

OrientationResidual::OrientationResidual(const Eigen::Quaterniond& q_WB_meas, const Eigen::MatrixXd& W, bool roll_pitch)
    : R_meas_T_(q_WB_meas.normalized().toRotationMatrix().transpose()), W_(W), roll_pitch_(roll_pitch) {
  g_meas_ = R_meas_T_.col(2);
  const Eigen::Vector3d a = g_meas_.unitOrthogonal();
  B_.col(0) = a;
  B_.col(1) = g_meas_.cross(a);
}

bool OrientationResidual::Evaluate(const NavState* const* x, double* residual, double* const* J) const {
  const Eigen::Matrix3d R = x[0]->R_WB();
  using RowJ = Eigen::Matrix<double, Eigen::Dynamic, NavState::kTangentDim, Eigen::RowMajor>;
  if (roll_pitch_) {
    const Eigen::Vector3d g_est = R.transpose().col(2);
    Eigen::Map<Eigen::Vector2d> res(residual);
    res = W_ * (B_.transpose() * g_est.cross(g_meas_));
    if (J && J[0]) {
      Eigen::Map<RowJ> j(J[0], 2, NavState::kTangentDim);
      j.setZero();
      // g_est(d) = Exp(-d) g_est ~ g_est + [g_est]x d;  d(g_est x g_meas) = -[g_meas]x d(g_est)
      j.block<2, 3>(0, NavState::kPhi) = -W_ * B_.transpose() * so3::Skew(g_meas_) * so3::Skew(g_est);
    }
    return true;
  }
  const Eigen::Vector3d phi = so3::Log(Eigen::Matrix3d(R_meas_T_ * R));
  Eigen::Map<Eigen::Vector3d> res(residual);
  res = W_ * phi;
  if (J && J[0]) {
    Eigen::Map<RowJ> j(J[0], 3, NavState::kTangentDim);
    j.setZero();
    j.block<3, 3>(0, NavState::kPhi) = W_ * so3::RightJacobianInverse(phi);
  }
  return true;
}

}  // namespace kestrel::orientation_prior
