// Eigen-ordered quaternion (x, y, z, w) with the tangent perturbation on the
// right, q [+] d = q * Exp(d), matching NavState and docs/math.md. (Ceres' own
// quaternion manifolds perturb on the left.)
#pragma once

#include <ceres/manifold.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kestrel {

class RightQuaternionManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 4; }
  int TangentSize() const override { return 3; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

/// Row-major 3 x 4 matrix L with L * PlusJacobian(q) = I: maps a tangent
/// Jacobian J (r x 3) to the ambient one, J * L (r x 4), that Ceres expects.
Eigen::Matrix<double, 3, 4, Eigen::RowMajor> TangentLift(const Eigen::Quaterniond& q);

}  // namespace kestrel
