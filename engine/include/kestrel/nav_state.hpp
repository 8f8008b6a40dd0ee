// The state of a body at one time, and its tangent space.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kestrel/time.hpp"

namespace kestrel {

/// State of a body at one time (docs/math.md "Conventions").
///
/// Tangent vector (15), ordering fixed for every Jacobian in Kestrel:
///   [ dphi (0..2) | dp (3..5) | dv (6..8) | dba (9..11) | dbg (12..14) ]
/// with R = R_bar * Exp(dphi) (right perturbation) and additive perturbations
/// for p, v (world frame) and the biases (body frame).
///
/// Bodies whose states carry only a position (a UGV's position variables)
/// use the same type; the engine keeps their other blocks constant.
struct NavState {
  static constexpr int kTangentDim = 15;
  static constexpr int kPhi = 0, kP = 3, kV = 6, kBa = 9, kBg = 12;
  using Tangent = Eigen::Matrix<double, kTangentDim, 1>;
  using Jacobian = Eigen::Matrix<double, kTangentDim, kTangentDim, Eigen::RowMajor>;

  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< attitude R_WB
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();             ///< position, m
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();             ///< velocity, m/s
  Eigen::Vector3d ba = Eigen::Vector3d::Zero();              ///< accel bias, m/s^2
  Eigen::Vector3d bg = Eigen::Vector3d::Zero();              ///< gyro bias, rad/s

  Eigen::Matrix3d R_WB() const { return q_WB.toRotationMatrix(); }

  /// this [+] d
  NavState Plus(const Tangent& d) const;
  /// this [-] other, so that other.Plus(this.Minus(other)) == this.
  Tangent Minus(const NavState& other) const;
};

}  // namespace kestrel
