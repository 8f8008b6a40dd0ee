#include "range_residual.hpp"

#include "kestrel/so3.hpp"

namespace kestrel::uwb_range {

RangeResidual::RangeResidual(double z, double sigma, const Eigen::Vector3d& l_a,
                             const Eigen::Vector3d& l_b)
    : z_(z), inv_sigma_(1.0 / sigma), l_a_(l_a), l_b_(l_b) {}

RangeResidual RangeResidual::ToAnchor(double z, double sigma, const Eigen::Vector3d& l_a,
                                      const Eigen::Vector3d& p_anchor) {
  RangeResidual r(z, sigma, l_a, Eigen::Vector3d::Zero());
  r.anchor_ = true;
  r.p_anchor_ = p_anchor;
  return r;
}

bool RangeResidual::Evaluate(const NavState* const* x, double* residual, double* const* J) const {
  const Eigen::Matrix3d Ra = x[0]->R_WB();
  const Eigen::Vector3d a = x[0]->p_W + Ra * l_a_;
  Eigen::Matrix3d Rb = Eigen::Matrix3d::Identity();
  Eigen::Vector3d b = p_anchor_;
  if (!anchor_) {
    Rb = x[1]->R_WB();
    b = x[1]->p_W + Rb * l_b_;
  }
  const Eigen::Vector3d d = a - b;
  const double n = d.norm();
  residual[0] = (n - z_) * inv_sigma_;
  if (!J) return true;
  // Unit direction; at coincident antennas the range has no gradient direction.
  const Eigen::RowVector3d u = n > 1e-9 ? Eigen::RowVector3d(d.transpose() / n) : Eigen::RowVector3d::Zero();
  if (J[0]) {
    Eigen::Map<Eigen::Matrix<double, 1, NavState::kTangentDim>> j(J[0]);
    j.setZero();
    j.segment<3>(NavState::kPhi) = -inv_sigma_ * u * Ra * so3::Skew(l_a_);
    j.segment<3>(NavState::kP) = inv_sigma_ * u;
  }
  if (!anchor_ && J[1]) {
    Eigen::Map<Eigen::Matrix<double, 1, NavState::kTangentDim>> j(J[1]);
    j.setZero();
    j.segment<3>(NavState::kPhi) = inv_sigma_ * u * Rb * so3::Skew(l_b_);
    j.segment<3>(NavState::kP) = -inv_sigma_ * u;
  }
  return true;
}

bool BiasedRangeResidual::Evaluate(const NavState* const* states, const double* const* variables, double* residual,
                                   double* const* jacobians, double* const* variable_jacobians) const {
  if (!range_.Evaluate(states, residual, jacobians)) return false;
  residual[0] += variables[0][0] * range_.inv_sigma();
  if (variable_jacobians && variable_jacobians[0]) variable_jacobians[0][0] = range_.inv_sigma();
  return true;
}

}  // namespace kestrel::uwb_range
