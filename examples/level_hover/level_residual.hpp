// Level during hover: while hovering, a quadcopter's roll and pitch are near
// zero, so the body z axis is near the world's up. The residual is the
// horizontal part of the body z axis in the world frame, per sigma:
//   r = P R_WB e_z / sigma,   P = [e_x^T; e_y^T] (world),
// which is about (pitch, -roll) in radians at yaw 0, for small tilts.
// Assumes a z-up world (ENU); in NED the same holds with the body z down.
#pragma once

#include <Eigen/Core>

#include "kestrel/state_residual.hpp"

namespace level_hover {

class LevelResidual final : public kestrel::StateResidual {
 public:
  explicit LevelResidual(double sigma) : inv_sigma_(1.0 / sigma) {}
  int Dimension() const override { return 2; }
  int NumStates() const override { return 1; }
  bool Evaluate(const kestrel::NavState* const* states, double* residual,
                double* const* jacobians) const override;

 private:
  double inv_sigma_;
};

}  // namespace level_hover
