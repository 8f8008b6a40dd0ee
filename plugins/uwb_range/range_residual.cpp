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

void RangeResidual::AntennaJacobians(const NavState* const* x, Eigen::RowVector3d* d_l_a,
                                     Eigen::RowVector3d* d_l_b) const {
  const Eigen::Matrix3d Ra = x[0]->R_WB();
  Eigen::Matrix3d Rb = Eigen::Matrix3d::Identity();
  Eigen::Vector3d b = p_anchor_;
  if (!anchor_) {
    Rb = x[1]->R_WB();
    b = x[1]->p_W + Rb * l_b_;
  }
  const Eigen::Vector3d d = x[0]->p_W + Ra * l_a_ - b;
  const double n = d.norm();
  const Eigen::RowVector3d u = n > 1e-9 ? Eigen::RowVector3d(d.transpose() / n) : Eigen::RowVector3d::Zero();
  *d_l_a = inv_sigma_ * u * Ra;
  *d_l_b = anchor_ ? Eigen::RowVector3d::Zero() : Eigen::RowVector3d(-inv_sigma_ * u * Rb);
}

std::vector<int> RangeVariables::Ids() const {
  std::vector<int> ids;
  for (int id : {bias, antenna_a, antenna_b})
    if (id >= 0) ids.push_back(id);
  return ids;
}

bool VariableRangeResidual::Evaluate(const NavState* const* states, const double* const* variables, double* residual,
                                     double* const* jacobians, double* const* variable_jacobians) const {
  int k = 0;
  const int k_bias = v_.bias >= 0 ? k++ : -1;
  const int k_a = v_.antenna_a >= 0 ? k++ : -1;
  const int k_b = v_.antenna_b >= 0 ? k++ : -1;
  const Eigen::Vector3d l_a = k_a >= 0 ? Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(variables[k_a])) : range_.antenna_a();
  const Eigen::Vector3d l_b = k_b >= 0 ? Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(variables[k_b])) : range_.antenna_b();
  const RangeResidual at = range_.WithAntennas(l_a, l_b);
  if (!at.Evaluate(states, residual, jacobians)) return false;
  if (k_bias >= 0) residual[0] += variables[k_bias][0] * at.inv_sigma();
  if (!variable_jacobians) return true;
  if (k_bias >= 0 && variable_jacobians[k_bias]) variable_jacobians[k_bias][0] = at.inv_sigma();
  if ((k_a >= 0 && variable_jacobians[k_a]) || (k_b >= 0 && variable_jacobians[k_b])) {
    Eigen::RowVector3d d_a, d_b;
    at.AntennaJacobians(states, &d_a, &d_b);
    if (k_a >= 0 && variable_jacobians[k_a]) Eigen::Map<Eigen::RowVector3d>{variable_jacobians[k_a]} = d_a;
    if (k_b >= 0 && variable_jacobians[k_b]) Eigen::Map<Eigen::RowVector3d>{variable_jacobians[k_b]} = d_b;
  }
  return true;
}

}  // namespace kestrel::uwb_range
