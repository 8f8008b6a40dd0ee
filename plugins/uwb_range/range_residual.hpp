// UWB range (docs/math.md): r = (|p_a + R_a l_a - p_b - R_b l_b| - z) / sigma.
// Between two bodies (2 states), or from body a to a fixed anchor p_b (1 state).
#pragma once

#include <Eigen/Core>

#include "kestrel/state_residual.hpp"
#include "kestrel/variable.hpp"

namespace kestrel::uwb_range {

class RangeResidual final : public StateResidual {
 public:
  /// Between bodies: antenna l_a on body a, l_b on body b (body frames, m).
  RangeResidual(double z, double sigma, const Eigen::Vector3d& l_a, const Eigen::Vector3d& l_b);
  /// To a fixed anchor at p_anchor (world, m).
  static RangeResidual ToAnchor(double z, double sigma, const Eigen::Vector3d& l_a,
                                const Eigen::Vector3d& p_anchor);
  int Dimension() const override { return 1; }
  int NumStates() const override { return anchor_ ? 1 : 2; }
  double inv_sigma() const { return inv_sigma_; }
  bool Evaluate(const NavState* const* states, double* residual,
                double* const* jacobians) const override;

 private:
  double z_, inv_sigma_;
  Eigen::Vector3d l_a_, l_b_;
  bool anchor_ = false;
  Eigen::Vector3d p_anchor_ = Eigen::Vector3d::Zero();
};

/// The same range with an unknown constant bias b (a vector variable of dim 1, m):
/// the measured range is the true one plus b, r = (|...| + b - z) / sigma.
class BiasedRangeResidual final : public VariableResidual {
 public:
  BiasedRangeResidual(RangeResidual range, int bias_variable)
      : VariableResidual({bias_variable}), range_(std::move(range)) {}
  int Dimension() const override { return 1; }
  int NumStates() const override { return range_.NumStates(); }
  bool Evaluate(const NavState* const* states, const double* const* variables, double* residual,
                double* const* jacobians, double* const* variable_jacobians) const override;

 private:
  RangeResidual range_;
};

}  // namespace kestrel::uwb_range
