// UWB range (docs/math.md): r = (|p_a + R_a l_a - p_b - R_b l_b| - z) / sigma.
// Between two bodies (2 states), or from body a to a fixed anchor p_b (1 state).
#pragma once

#include <Eigen/Core>
#include <vector>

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
  /// The same range between other antennas (body frames, m).
  RangeResidual WithAntennas(const Eigen::Vector3d& l_a, const Eigen::Vector3d& l_b) const {
    RangeResidual r = *this;
    r.l_a_ = l_a;
    r.l_b_ = l_b;
    return r;
  }
  const Eigen::Vector3d& antenna_a() const { return l_a_; }
  const Eigen::Vector3d& antenna_b() const { return l_b_; }
  /// d r / d l_a and d r / d l_b (1 x 3 each) at the states; l_b's is zero to an anchor.
  void AntennaJacobians(const NavState* const* states, Eigen::RowVector3d* d_l_a, Eigen::RowVector3d* d_l_b) const;
  bool Evaluate(const NavState* const* states, double* residual,
                double* const* jacobians) const override;

 private:
  double z_, inv_sigma_;
  Eigen::Vector3d l_a_, l_b_;
  bool anchor_ = false;
  Eigen::Vector3d p_anchor_ = Eigen::Vector3d::Zero();
};

/// Which parts of a range are variables: a constant bias b (a vector of dim 1, m: the
/// measured range is the true one plus b) and the antennas' lever arms l_a, l_b (vectors
/// of dim 3, m, in their bodies' frames); -1: the part is the constant of the range.
struct RangeVariables {
  int bias = -1, antenna_a = -1, antenna_b = -1;
  bool any() const { return bias >= 0 || antenna_a >= 0 || antenna_b >= 0; }
  /// The ids present, in the order bias, antenna_a, antenna_b (VariableIds()).
  std::vector<int> Ids() const;
};

/// The range with some of its parts as variables (RangeVariables):
///   r = (|p_a + R_a l_a - p_b - R_b l_b| + b - z) / sigma,
///   d r / d b = 1 / sigma,  d r / d l_a = u^T R_a / sigma,  d r / d l_b = -u^T R_b / sigma
/// (u the unit vector from b's antenna to a's); the state Jacobians are the constant range's at
/// the variables' values.
class VariableRangeResidual final : public VariableResidual {
 public:
  VariableRangeResidual(RangeResidual range, RangeVariables variables)
      : VariableResidual(variables.Ids()), range_(std::move(range)), v_(variables) {}
  int Dimension() const override { return 1; }
  int NumStates() const override { return range_.NumStates(); }
  bool Evaluate(const NavState* const* states, const double* const* variables, double* residual,
                double* const* jacobians, double* const* variable_jacobians) const override;

 private:
  RangeResidual range_;
  RangeVariables v_;
};

}  // namespace kestrel::uwb_range
