// Velocity prior (docs/math.md 5.5 and 9.3). The predicted measurement, in
// the sensor frame S mounted at (R_BS, t_BS) on the body:
//   frame body:  h = R_BS^T (R_WB^T v_W + w_B x t_BS)   (visual odometry, wheel odometry)
//   frame world: h = v_W + R_WB (w_B x t_BS)
// r = W (h - z), W the square-root information (diagonal 1/sigma, or from the
// message's covariance). w_B, the body's angular rate at the stamp, is held
// constant (taken when the factor is made); without a lever arm it does not enter.
#pragma once

#include <Eigen/Core>

#include "kestrel/sensor_frame.hpp"
#include "kestrel/state_residual.hpp"

namespace kestrel::velocity {

class VelocityResidual final : public StateResidual {
 public:
  /// Per-axis sigma, sensor frame = body frame.
  VelocityResidual(const Eigen::Vector3d& z, const Eigen::Vector3d& sigma, bool body_frame);
  /// General: W 3x3 square-root information, the sensor's mounting, w_B (rad/s).
  VelocityResidual(const Eigen::Vector3d& z, const Eigen::Matrix3d& W, bool body_frame, const SensorFrame& frame,
                   const Eigen::Vector3d& w_B);
  int Dimension() const override { return 3; }
  int NumStates() const override { return 1; }
  bool Evaluate(const NavState* const* states, double* residual,
                double* const* jacobians) const override;

 private:
  Eigen::Vector3d z_;
  Eigen::Matrix3d W_;
  bool body_frame_;
  Eigen::Matrix3d R_SB_ = Eigen::Matrix3d::Identity();  ///< R_BS^T
  Eigen::Vector3d lever_velocity_B_ = Eigen::Vector3d::Zero();  ///< w_B x t_BS
};

}  // namespace kestrel::velocity
