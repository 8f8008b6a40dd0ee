// Synthetic trajectories with exact truth, for tests of plugins and pipelines.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kestrel/nav_state.hpp"

namespace kestrel::testing {

/// The noise-free IMU of docs/math.md: specific force a_m = R_WB^T (a_W - g_W)
/// and angular rate w_m = w_B, as the 6-vector (ax ay az wx wy wz).
Eigen::Matrix<double, 6, 1> IdealImu(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& a_W,
                                     const Eigen::Vector3d& w_B, const Eigen::Vector3d& g_W);

/// A smooth 3D trajectory: each position axis and each Euler angle
/// (roll, pitch, yaw) is offset + sum of two sinusoids of time. Everything
/// (pose, velocity, acceleration, body rates) is analytic.
class SmoothScenario {
 public:
  struct Axis {
    double offset = 0, a1 = 0, f1 = 0, ph1 = 0, a2 = 0, f2 = 0, ph2 = 0;  // f in Hz
    double rate = 0;  ///< linear term per second
  };
  /// Position axes x, y, z (m) and angles roll, pitch, yaw (rad).
  SmoothScenario(Axis x, Axis y, Axis z, Axis roll, Axis pitch, Axis yaw);
  /// A 3D figure-of-eight (+-10 m by +-5 m, z 2 m +- 0.6 m) with sideways weaving:
  /// speeds 0.1-3.1 m/s (mean ~1.45), horizontal accelerations ~1-1.5 m/s^2,
  /// roll and pitch within +-0.18 rad, yaw sweeping +-1.35 rad.
  static SmoothScenario Figure8();

  Eigen::Vector3d Position(double t) const;
  Eigen::Vector3d Velocity(double t) const;
  Eigen::Vector3d Acceleration(double t) const;
  Eigen::Matrix3d Rotation(double t) const;   ///< R_WB
  Eigen::Vector3d BodyRate(double t) const;   ///< w_B such that dR/dt = R [w_B]x
  NavState State(double t) const;             ///< zero biases

  /// Noise-free IMU sample (ax ay az wx wy wz): a_m = R^T (a - g), w_m = w_B.
  Eigen::Matrix<double, 6, 1> Imu(double t, const Eigen::Vector3d& g_W) const;

  /// Roll, pitch, yaw (derivative 0) or their time derivatives (1, 2).
  Eigen::Vector3d Angles(double t, int derivative) const;
  /// The body rate w_B of R = Rz(yaw) Ry(pitch) Rx(roll) from the angles and their rates.
  static Eigen::Vector3d BodyRateFromEulerRates(const Eigen::Vector3d& angles,
                                                const Eigen::Vector3d& rates);

 private:
  Axis axes_[6];
};

}  // namespace kestrel::testing
