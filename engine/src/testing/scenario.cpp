// Synthetic trajectories with exact truth (kestrel/testing/scenario.hpp).
//
// Each axis is  v(t) = offset + rate*t + a1*sin(2 pi f1 t + ph1) + a2*sin(2 pi f2 t + ph2),
// differentiated analytically. Attitude R_WB = Rz(yaw) * Ry(pitch) * Rx(roll)
// (so3::FromRollPitchYaw); its body rate follows the Euler-angle-rate
// kinematics w_B = E(roll, pitch) * [droll, dpitch, dyaw]^T with
//   E = [ 1   0        -sin(pitch)           ]
//       [ 0   cos(roll) sin(roll)*cos(pitch) ]
//       [ 0  -sin(roll) cos(roll)*cos(pitch) ]
// (w_B = Rx^T Ry^T [0,0,dyaw] + Rx^T [0,dpitch,0] + [droll,0,0]).
#include "kestrel/testing/scenario.hpp"

#include <cmath>

#include "kestrel/so3.hpp"

namespace kestrel::testing {
namespace {

/// The `derivative`-th time derivative (0, 1 or 2) of one axis at t.
double Evaluate(const SmoothScenario::Axis& a, double t, int derivative) {
  const double w1 = 2.0 * M_PI * a.f1, w2 = 2.0 * M_PI * a.f2;
  const double s1 = std::sin(w1 * t + a.ph1), c1 = std::cos(w1 * t + a.ph1);
  const double s2 = std::sin(w2 * t + a.ph2), c2 = std::cos(w2 * t + a.ph2);
  switch (derivative) {
    case 0:
      return a.offset + a.rate * t + a.a1 * s1 + a.a2 * s2;
    case 1:
      return a.rate + a.a1 * w1 * c1 + a.a2 * w2 * c2;
    default:
      return -a.a1 * w1 * w1 * s1 - a.a2 * w2 * w2 * s2;
  }
}

}  // namespace

SmoothScenario::SmoothScenario(Axis x, Axis y, Axis z, Axis roll, Axis pitch, Axis yaw)
    : axes_{x, y, z, roll, pitch, yaw} {}

SmoothScenario SmoothScenario::Figure8() {
  // Lissajous 1:2 in the horizontal plane: x spans +-10 m, y +-5 m (a "20 m"
  // figure-of-eight), period 50 s, plus faster sideways weaving (0.2-0.25 Hz)
  // that gives horizontal accelerations of about 1-1.5 m/s^2, as an agile
  // quadcopter flies, so that yaw is observable. Speeds up to ~3 m/s.
  // z = 2 m +- ~0.6 m.
  Axis x{0.0, 10.0, 0.02, 0.0, 0.80, 0.20, 0.5};
  Axis y{0.0, 5.0, 0.04, 0.0, 0.60, 0.25, 1.0};
  Axis z{2.0, 0.5, 0.03, 0.0, 0.10, 0.17, 0.7};
  // Roll and pitch within +-0.18 rad; yaw sweeps +-1.35 rad around 0.3 rad.
  Axis roll{0.0, 0.12, 0.11, 0.0, 0.06, 0.31, 0.4};
  Axis pitch{0.0, 0.10, 0.09, 1.0, 0.08, 0.27, 2.0};
  Axis yaw{0.3, 1.2, 0.02, 0.5, 0.15, 0.13, 0.0};
  return SmoothScenario(x, y, z, roll, pitch, yaw);
}

Eigen::Vector3d SmoothScenario::Angles(double t, int derivative) const {
  return {Evaluate(axes_[3], t, derivative), Evaluate(axes_[4], t, derivative),
          Evaluate(axes_[5], t, derivative)};
}

Eigen::Vector3d SmoothScenario::Position(double t) const {
  return {Evaluate(axes_[0], t, 0), Evaluate(axes_[1], t, 0), Evaluate(axes_[2], t, 0)};
}

Eigen::Vector3d SmoothScenario::Velocity(double t) const {
  return {Evaluate(axes_[0], t, 1), Evaluate(axes_[1], t, 1), Evaluate(axes_[2], t, 1)};
}

Eigen::Vector3d SmoothScenario::Acceleration(double t) const {
  return {Evaluate(axes_[0], t, 2), Evaluate(axes_[1], t, 2), Evaluate(axes_[2], t, 2)};
}

Eigen::Matrix3d SmoothScenario::Rotation(double t) const {
  const Eigen::Vector3d a = Angles(t, 0);
  return so3::FromRollPitchYaw(a(0), a(1), a(2));
}

Eigen::Vector3d SmoothScenario::BodyRate(double t) const {
  return BodyRateFromEulerRates(Angles(t, 0), Angles(t, 1));
}

Eigen::Vector3d SmoothScenario::BodyRateFromEulerRates(const Eigen::Vector3d& a,
                                                       const Eigen::Vector3d& d) {
  // d = droll, dpitch, dyaw
  const double sr = std::sin(a(0)), cr = std::cos(a(0));
  const double sp = std::sin(a(1)), cp = std::cos(a(1));
  return {d(0) - sp * d(2), cr * d(1) + sr * cp * d(2), -sr * d(1) + cr * cp * d(2)};
}

NavState SmoothScenario::State(double t) const {
  NavState x;
  x.q_WB = Eigen::Quaterniond(Rotation(t)).normalized();
  x.p_W = Position(t);
  x.v_W = Velocity(t);
  return x;
}

Eigen::Matrix<double, 6, 1> IdealImu(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& a_W,
                                     const Eigen::Vector3d& w_B, const Eigen::Vector3d& g_W) {
  Eigen::Matrix<double, 6, 1> m;
  m.head<3>() = R_WB.transpose() * (a_W - g_W);
  m.tail<3>() = w_B;
  return m;
}

Eigen::Matrix<double, 6, 1> SmoothScenario::Imu(double t, const Eigen::Vector3d& g_W) const {
  return IdealImu(Rotation(t), Acceleration(t), BodyRate(t), g_W);
}

}  // namespace kestrel::testing
