// SO(3) maps used by every plugin (conventions of docs/math.md: tangent
// perturbations on the right, R = R_bar * Exp(dphi)).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kestrel::so3 {

/// [x]x, so that Skew(a) * b = a x b.
Eigen::Matrix3d Skew(const Eigen::Vector3d& x);

/// Exponential map R^3 -> SO(3) (Rodrigues; Taylor expansion near zero).
Eigen::Matrix3d Exp(const Eigen::Vector3d& phi);
Eigen::Quaterniond ExpQ(const Eigen::Vector3d& phi);

/// Logarithm SO(3) -> R^3, angle in [0, pi].
Eigen::Vector3d Log(const Eigen::Matrix3d& R);
Eigen::Vector3d Log(const Eigen::Quaterniond& q);

/// Right Jacobian: Exp(phi + d) ~= Exp(phi) * Exp(Jr(phi) * d).
/// Jr(phi) = I - (1-cos t)/t^2 [phi]x + (t - sin t)/t^3 [phi]x^2, t = |phi|.
Eigen::Matrix3d RightJacobian(const Eigen::Vector3d& phi);

/// Inverse right Jacobian: Log(Exp(phi) * Exp(d)) ~= phi + JrInv(phi) * d.
Eigen::Matrix3d RightJacobianInverse(const Eigen::Vector3d& phi);

/// Roll, pitch, yaw (rad) of R_WB with R = Rz(yaw) * Ry(pitch) * Rx(roll).
Eigen::Vector3d RollPitchYaw(const Eigen::Matrix3d& R);
Eigen::Matrix3d FromRollPitchYaw(double roll, double pitch, double yaw);

/// Wraps an angle to (-pi, pi].
double WrapAngle(double a);

}  // namespace kestrel::so3
