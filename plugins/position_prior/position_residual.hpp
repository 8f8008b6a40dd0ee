// Position prior (../MATH.md): r = (p_W + R_WB * l_B - z_W) / sigma, per axis.
// The paper's LiDAR "GPS factor": the UGV's LiDAR detection of the UAV,
// expressed in the world frame.
#pragma once

#include <Eigen/Core>

#include "kestrel/state_residual.hpp"

namespace kestrel::position_prior {

class PositionResidual final : public StateResidual {
 public:
  /// z_W: measured world position of the point at lever arm l_B (body frame)
  /// of the body; sigma: per-axis standard deviation, m (all > 0).
  PositionResidual(const Eigen::Vector3d& z_W, const Eigen::Vector3d& l_B,
                   const Eigen::Vector3d& sigma);
  int Dimension() const override { return 3; }
  int NumStates() const override { return 1; }
  bool Evaluate(const NavState* const* states, double* residual,
                double* const* jacobians) const override;

 private:
  Eigen::Vector3d z_W_, l_B_, inv_sigma_;
};

}  // namespace kestrel::position_prior
