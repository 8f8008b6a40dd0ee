// The prior a `variables:` entry declares: r = (x - mean) / sigma for a vector,
// r = Log(mean^-1 q) / sigma for a rotation (per axis), on the variable alone.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "kestrel/variable.hpp"

namespace kestrel {

class VariablePrior final : public VariableResidual {
 public:
  /// mean: ambient values (a rotation's quaternion x y z w); sigma: per tangent axis.
  VariablePrior(int variable_id, VariableKind kind, std::vector<double> mean, std::vector<double> sigma);
  int Dimension() const override { return static_cast<int>(inv_sigma_.size()); }
  int NumStates() const override { return 0; }
  bool Evaluate(const NavState* const* states, const double* const* variables, double* residual,
                double* const* jacobians, double* const* variable_jacobians) const override;

 private:
  VariableKind kind_;
  Eigen::VectorXd mean_;  ///< vector: the mean
  Eigen::Quaterniond q_mean_;
  Eigen::VectorXd inv_sigma_;
};

}  // namespace kestrel
