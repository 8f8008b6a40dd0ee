// Orientation prior (docs/math.md 9.4): the attitude R_WS of a sensor frame S
// mounted on the body by R_BS, as an IMU with a filter (sensor_msgs/Imu
// orientation), a pose or attitude columns give it. Z = R_WS_meas R_BS^T is
// the measured body attitude.
//   full:        r = W Log(Z^T R_WB)                         (3, body-frame axes)
//   roll_pitch:  r = W B^T (g_est x g_meas), g = R^T e_z     (2: tilt only, yaw free)
// where g is the world's vertical in the body frame and B two unit vectors
// orthogonal to g_meas; for small errors r = W (the error rotation's part
// orthogonal to the vertical), so a tilt sigma means what it says.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kestrel/state_residual.hpp"

namespace kestrel::orientation_prior {

class OrientationResidual final : public StateResidual {
 public:
  /// full: W 3x3; roll_pitch: W 2x2 (on the two tilt axes). q_WB_meas: the measured body attitude.
  OrientationResidual(const Eigen::Quaterniond& q_WB_meas, const Eigen::MatrixXd& W, bool roll_pitch);
  int Dimension() const override { return roll_pitch_ ? 2 : 3; }
  int NumStates() const override { return 1; }
  bool Evaluate(const NavState* const* states, double* residual, double* const* jacobians) const override;

  /// The two tilt axes (body frame, orthonormal, orthogonal to g_meas): columns of B.
  const Eigen::Matrix<double, 3, 2>& TiltBasis() const { return B_; }

 private:
  Eigen::Matrix3d R_meas_T_;  ///< Z^T
  Eigen::Vector3d g_meas_;    ///< Z^T e_z
  Eigen::Matrix<double, 3, 2> B_;
  Eigen::MatrixXd W_;
  bool roll_pitch_;
};

}  // namespace kestrel::orientation_prior
