// Altimeter (docs/math.md). Height of the sensor above a flat reference level:
//   h = up . (p_W + R_WB l_B) - h0
// elevation mode:     r = (h - z) / sigma
// range-finder mode:  r = (h / c - z) / sigma, c = -up . (R_WB b_B), the cosine
//                     of the beam's tilt (beam axis b_B, pointing down when level).
// `up` is the world's up direction: (0, 0, 1) for ENU, (0, 0, -1) for NED.
#pragma once

#include <Eigen/Core>

#include "kestrel/state_residual.hpp"
#include "kestrel/variable.hpp"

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

  /// The same measurement against another reference height h0.
  AltimeterResidual WithReference(double reference_height) const {
    AltimeterResidual r = *this;
    r.m_.reference_height = reference_height;
    return r;
  }
  /// d r / d h0 at the state: -1 / sigma (elevation), -1 / (c sigma) (range finder).
  double ReferenceJacobian(const NavState& x) const;

 private:
  /// The beam's cosine c as Evaluate uses it (held at min_cos_tilt below it).
  double CosTilt(const Eigen::Matrix3d& R) const;

  double z_, inv_sigma_;
  Model m_;
};

/// The altimeter against an unknown reference height h0 (a vector variable of
/// dim 1, m: a barometer's zero level, a floor's height), r as above at h0.
class ReferenceHeightResidual final : public VariableResidual {
 public:
  ReferenceHeightResidual(AltimeterResidual altimeter, int reference_variable)
      : VariableResidual({reference_variable}), altimeter_(std::move(altimeter)) {}
  int Dimension() const override { return 1; }
  int NumStates() const override { return 1; }
  bool Evaluate(const NavState* const* states, const double* const* variables, double* residual,
                double* const* jacobians, double* const* variable_jacobians) const override;

 private:
  AltimeterResidual altimeter_;
};

}  // namespace kestrel::altimeter
