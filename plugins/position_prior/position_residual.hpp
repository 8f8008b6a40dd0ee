// Position prior (docs/math.md).
// Absolute (1 state):  r = (p_W + R_WB l_B - z_W) / sigma, per axis: the
//   study's LiDAR "GPS factor", a world-frame position of the body.
// Relative (2 states, bodies a and b): the point l_B of body a measured from
//   body b's origin, in the world frame or in b's body frame:
//   r = (F (p_a + R_a l_B - p_b) - z) / sigma, F = I or R_b^T.
#pragma once

#include <Eigen/Core>

#include "kestrel/state_residual.hpp"
#include "kestrel/variable.hpp"

namespace kestrel::position_prior {

class PositionResidual final : public StateResidual {
 public:
  /// Absolute: z_W measured world position of the point at lever arm l_B;
  /// sigma per axis (m, all > 0).
  PositionResidual(const Eigen::Vector3d& z_W, const Eigen::Vector3d& l_B,
                   const Eigen::Vector3d& sigma);
  /// Relative to a second body; in_b_frame: z is expressed in b's body frame.
  static PositionResidual Relative(const Eigen::Vector3d& z, const Eigen::Vector3d& l_B,
                                   const Eigen::Vector3d& sigma, bool in_b_frame);
  /// Whitens by a full square-root information W (W^T W = C^-1) instead of 1/sigma.
  void SetSqrtInformation(const Eigen::Matrix3d& W) { W_ = W; }
  const Eigen::Matrix3d& SqrtInformation() const { return W_; }
  /// The same measurement of another point (lever arm l_B) of the first body.
  PositionResidual WithLeverArm(const Eigen::Vector3d& l_B) const {
    PositionResidual r = *this;
    r.l_B_ = l_B;
    return r;
  }
  /// d r / d l_B (3 x 3) at the states: W F R_a.
  Eigen::Matrix3d LeverArmJacobian(const NavState* const* states) const;
  int Dimension() const override { return 3; }
  int NumStates() const override { return relative_ ? 2 : 1; }
  bool Evaluate(const NavState* const* states, double* residual,
                double* const* jacobians) const override;

 private:
  Eigen::Vector3d z_, l_B_;
  Eigen::Matrix3d W_;
  bool relative_ = false, in_b_frame_ = false;
};

/// An absolute position measured at an unknown time offset dt (a vector variable of
/// dim 1, s) from its stamp: the sensor's clock is dt behind the IMU's. To first
/// order in dt, r = W (p + R l + v dt - z): the point moves with the body's velocity
/// (its rotation rate's share of a lever arm's motion is neglected).
class TimeOffsetPositionResidual final : public VariableResidual {
 public:
  TimeOffsetPositionResidual(PositionResidual position, int offset_variable)
      : VariableResidual({offset_variable}), position_(std::move(position)) {}
  int Dimension() const override { return 3; }
  int NumStates() const override { return 1; }
  bool Evaluate(const NavState* const* states, const double* const* variables, double* residual,
                double* const* jacobians, double* const* variable_jacobians) const override;

 private:
  PositionResidual position_;
};

/// A position of a point whose lever arm l_B is a variable (a vector of dim 3, m,
/// in the first body's frame): the residual of PositionResidual at l_B, with
/// d r / d l_B = W F R_a.
class LeverArmPositionResidual final : public VariableResidual {
 public:
  LeverArmPositionResidual(PositionResidual position, int lever_arm_variable)
      : VariableResidual({lever_arm_variable}), position_(std::move(position)) {}
  int Dimension() const override { return 3; }
  int NumStates() const override { return position_.NumStates(); }
  bool Evaluate(const NavState* const* states, const double* const* variables, double* residual,
                double* const* jacobians, double* const* variable_jacobians) const override;

 private:
  PositionResidual position_;
};

}  // namespace kestrel::position_prior
