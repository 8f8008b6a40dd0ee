#include "altimeter_residual.hpp"

#include <algorithm>

#include "kestrel/so3.hpp"

namespace kestrel::altimeter {

AltimeterResidual::AltimeterResidual(double z, double sigma, const Model& model)
    : z_(z), inv_sigma_(1.0 / sigma), m_(model) {}

bool AltimeterResidual::Evaluate(const NavState* const* x, double* residual, double* const* J) const {
  const Eigen::Matrix3d R = x[0]->R_WB();
  const Eigen::RowVector3d up = m_.up.transpose();
  const double h = up.dot(x[0]->p_W + R * m_.lever_arm) - m_.reference_height;
  Eigen::Matrix<double, 1, NavState::kTangentDim> dh = Eigen::Matrix<double, 1, NavState::kTangentDim>::Zero();
  dh.segment<3>(NavState::kPhi) = -up * R * so3::Skew(m_.lever_arm);
  dh.segment<3>(NavState::kP) = up;
  double predicted = h;
  Eigen::Matrix<double, 1, NavState::kTangentDim> dpred = dh;
  if (m_.range_finder) {
    const double c = CosTilt(R);
    Eigen::Matrix<double, 1, NavState::kTangentDim> dc = Eigen::Matrix<double, 1, NavState::kTangentDim>::Zero();
    if (-up.dot(R * m_.beam_axis) >= m_.min_cos_tilt) dc.segment<3>(NavState::kPhi) = up * R * so3::Skew(m_.beam_axis);
    predicted = h / c;
    dpred = dh / c - (h / (c * c)) * dc;
  }
  residual[0] = (predicted - z_) * inv_sigma_;
  if (J && J[0]) {
    Eigen::Map<Eigen::Matrix<double, 1, NavState::kTangentDim>> j(J[0]);
    j = inv_sigma_ * dpred;
  }
  return true;
}

double AltimeterResidual::CosTilt(const Eigen::Matrix3d& R) const {
  return std::max(-m_.up.dot(R * m_.beam_axis), m_.min_cos_tilt);
}

double AltimeterResidual::ReferenceJacobian(const NavState& x) const {
  return -inv_sigma_ / (m_.range_finder ? CosTilt(x.R_WB()) : 1.0);
}

bool ReferenceHeightResidual::Evaluate(const NavState* const* states, const double* const* variables, double* residual,
                                       double* const* jacobians, double* const* variable_jacobians) const {
  const AltimeterResidual at = altimeter_.WithReference(variables[0][0]);
  if (!at.Evaluate(states, residual, jacobians)) return false;
  if (variable_jacobians && variable_jacobians[0]) variable_jacobians[0][0] = at.ReferenceJacobian(*states[0]);
  return true;
}

}  // namespace kestrel::altimeter
