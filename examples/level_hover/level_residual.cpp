#include "level_residual.hpp"

#include "kestrel/so3.hpp"

namespace level_hover {

bool LevelResidual::Evaluate(const kestrel::NavState* const* x, double* residual, double* const* J) const {
  using kestrel::NavState;
  const Eigen::Matrix3d R = x[0]->R_WB();
  const Eigen::Vector3d z = R.col(2);
  residual[0] = inv_sigma_ * z.x();
  residual[1] = inv_sigma_ * z.y();
  if (J && J[0]) {
    Eigen::Map<Eigen::Matrix<double, 2, NavState::kTangentDim, Eigen::RowMajor>> j(J[0]);
    j.setZero();
    // d(R Exp(d) e_z)/dd = -R [e_z]x
    const Eigen::Matrix3d D = -R * kestrel::so3::Skew(Eigen::Vector3d::UnitZ());
    j.block<2, 3>(0, NavState::kPhi) = inv_sigma_ * D.topRows<2>();
  }
  return true;
}

}  // namespace level_hover
