// Velocity prior (docs/math.md): world frame r = (v_W - z) / sigma, or body
// frame r = (R_WB^T v_W - z) / sigma (visual odometry), per-axis sigmas.
#pragma once

#include <Eigen/Core>

#include "kestrel/state_residual.hpp"

namespace kestrel::velocity {

class VelocityResidual final : public StateResidual {
 public:
  VelocityResidual(const Eigen::Vector3d& z, const Eigen::Vector3d& sigma, bool body_frame);
  int Dimension() const override { return 3; }
  int NumStates() const override { return 1; }
  bool Evaluate(const NavState* const* states, double* residual,
                double* const* jacobians) const override;

 private:
  Eigen::Vector3d z_, inv_sigma_;
  bool body_frame_;
};

}  // namespace kestrel::velocity
