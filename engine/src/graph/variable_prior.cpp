#include "graph/variable_prior.hpp"

#include "kestrel/so3.hpp"

namespace kestrel {

VariablePrior::VariablePrior(int variable_id, VariableKind kind, std::vector<double> mean, std::vector<double> sigma)
    : VariableResidual({variable_id}), kind_(kind) {
  inv_sigma_ = Eigen::Map<const Eigen::VectorXd>(sigma.data(), static_cast<Eigen::Index>(sigma.size())).cwiseInverse();
  if (kind_ == VariableKind::kRotation)
    q_mean_ = Eigen::Quaterniond(mean[3], mean[0], mean[1], mean[2]).normalized();
  else
    mean_ = Eigen::Map<const Eigen::VectorXd>(mean.data(), static_cast<Eigen::Index>(mean.size()));
}

bool VariablePrior::Evaluate(const NavState* const*, const double* const* variables, double* residual, double* const*,
                             double* const* variable_jacobians) const {
  const int n = Dimension();
  Eigen::Map<Eigen::VectorXd> r(residual, n);
  if (kind_ == VariableKind::kRotation) {
    const double* v = variables[0];
    const Eigen::Quaterniond q(v[3], v[0], v[1], v[2]);
    const Eigen::Vector3d e = so3::Log(q_mean_.conjugate() * q);
    r = inv_sigma_.cwiseProduct(e);
    if (variable_jacobians && variable_jacobians[0]) {
      // d Log(mean^-1 q Exp(d)) / d d = Jr^-1(e).
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> J(variable_jacobians[0]);
      J = inv_sigma_.asDiagonal() * so3::RightJacobianInverse(e);
    }
  } else {
    const Eigen::Map<const Eigen::VectorXd> x(variables[0], n);
    r = inv_sigma_.cwiseProduct(x - mean_);
    if (variable_jacobians && variable_jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(variable_jacobians[0], n, n);
      J = inv_sigma_.asDiagonal();
    }
  }
  return r.allFinite();
}

}  // namespace kestrel
