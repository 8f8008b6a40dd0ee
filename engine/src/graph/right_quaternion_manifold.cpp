#include "graph/right_quaternion_manifold.hpp"

#include "kestrel/so3.hpp"

namespace kestrel {

bool RightQuaternionManifold::Plus(const double* x, const double* delta,
                                   double* x_plus_delta) const {
  Eigen::Map<const Eigen::Quaterniond> q(x);
  Eigen::Map<const Eigen::Vector3d> d(delta);
  Eigen::Map<Eigen::Quaterniond> out(x_plus_delta);
  out = (q * so3::ExpQ(d)).normalized();
  return true;
}

bool RightQuaternionManifold::PlusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<const Eigen::Quaterniond> q(x);
  Eigen::Map<Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> J(jacobian);
  for (int k = 0; k < 3; ++k) {
    Eigen::Quaterniond e(0.0, 0.0, 0.0, 0.0);
    e.vec()[k] = 0.5;
    J.col(k) = (q * e).coeffs();
  }
  return true;
}

bool RightQuaternionManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  Eigen::Map<const Eigen::Quaterniond> qy(y), qx(x);
  Eigen::Map<Eigen::Vector3d> out(y_minus_x);
  out = so3::Log(qx.conjugate() * qy);
  return true;
}

bool RightQuaternionManifold::MinusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<const Eigen::Quaterniond> q(x);
  Eigen::Map<Eigen::Matrix<double, 3, 4, Eigen::RowMajor>> J(jacobian);
  J = TangentLift(q);
  return true;
}

Eigen::Matrix<double, 3, 4, Eigen::RowMajor> TangentLift(const Eigen::Quaterniond& q) {
  // d = 2 vec(q^* (x) dq) to first order; linear in dq, so column j is the image
  // of the j-th basis quaternion (coefficient order x, y, z, w).
  Eigen::Matrix<double, 3, 4, Eigen::RowMajor> L;
  const Eigen::Quaterniond qc = q.conjugate();
  for (int j = 0; j < 4; ++j) {
    Eigen::Quaterniond e;
    e.coeffs().setZero();
    e.coeffs()[j] = 1.0;
    L.col(j) = 2.0 * (qc * e).vec();
  }
  return L;
}

}  // namespace kestrel
