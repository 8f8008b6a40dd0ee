#include "kestrel/so3.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel::so3 {

Eigen::Matrix3d Skew(const Eigen::Vector3d& x) {
  Eigen::Matrix3d S;
  S << 0, -x.z(), x.y(), x.z(), 0, -x.x(), -x.y(), x.x(), 0;
  return S;
}

Eigen::Matrix3d Exp(const Eigen::Vector3d& phi) { return ExpQ(phi).toRotationMatrix(); }

Eigen::Quaterniond ExpQ(const Eigen::Vector3d& phi) {
  const double t = phi.norm();
  if (t < 1e-8) {
    Eigen::Quaterniond q(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z());
    return q.normalized();
  }
  const Eigen::Vector3d axis = phi / t;
  const double s = std::sin(0.5 * t);
  return Eigen::Quaterniond(std::cos(0.5 * t), s * axis.x(), s * axis.y(), s * axis.z());
}

Eigen::Vector3d Log(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // angle in [0, pi]
  const Eigen::Vector3d v = q.vec();
  const double n = v.norm();
  if (n < 1e-8) return 2.0 * v / q.w();  // first order; q.w() ~ 1
  const double angle = 2.0 * std::atan2(n, q.w());
  return angle * v / n;
}

Eigen::Vector3d Log(const Eigen::Matrix3d& R) { return Log(Eigen::Quaterniond(R)); }

Eigen::Matrix3d RightJacobian(const Eigen::Vector3d& phi) {
  const double t = phi.norm();
  const Eigen::Matrix3d S = Skew(phi);
  if (t < 1e-5) return Eigen::Matrix3d::Identity() - 0.5 * S + S * S / 6.0;
  const double t2 = t * t;
  return Eigen::Matrix3d::Identity() - (1.0 - std::cos(t)) / t2 * S +
         (t - std::sin(t)) / (t2 * t) * S * S;
}

Eigen::Matrix3d RightJacobianInverse(const Eigen::Vector3d& phi) {
  const double t = phi.norm();
  const Eigen::Matrix3d S = Skew(phi);
  if (t < 1e-5) return Eigen::Matrix3d::Identity() + 0.5 * S + S * S / 12.0;
  const double t2 = t * t;
  return Eigen::Matrix3d::Identity() + 0.5 * S +
         (1.0 / t2 - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t))) * S * S;
}

Eigen::Vector3d RollPitchYaw(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

Eigen::Matrix3d FromRollPitchYaw(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

double WrapAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0) a += 2.0 * M_PI;
  return a - M_PI;
}

}  // namespace kestrel::so3
