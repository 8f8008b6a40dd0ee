// Altimeter (docs/math.md). Height of the sensor above a flat reference level:
//   h = up . (p_W + R_WB l_B) - h0
// elevation mode:     r = (h - z) / sigma
// range-finder mode:  r = (h / c - z) / sigma, c = -up . (R_WB b_B), the cosine
//                     of the beam's tilt (beam axis b_B, pointing down when level).
// `up` is the world's up direction: (0, 0, 1) for ENU, (0, 0, -1) for NED.
#pragma once

#include <Eigen/Core>

#include "kestrel/state_residual.hpp"

namespace kestrel::altimeter {

class AltimeterResidual final : public StateResidual {
 public:
  struct Model {
    Eigen::Vector3d up{0, 0, 1};
    double reference_height = 0;  ///< h0, m along up
    Eigen::Vector3d lever_arm{0, 0, 0};
    bool range_finder = false;
    Eigen::Vector3d beam_axis{0, 0, -1};
    double min_cos_tilt = 0.2;  ///< below this the beam's cosine is held (no gradient)
  };
  AltimeterResidual(double z, double sigma, const Model& model);
  int Dimension() const override { return 1; }
  int NumStates() const override { return 1; }
  bool Evaluate(const NavState* const* states, double* residual,
                double* const* jacobians) const override;

 private:
  double z_, inv_sigma_;
  Model m_;
};

}  // namespace kestrel::altimeter
