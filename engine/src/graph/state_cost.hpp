// The single adapter between Kestrel factors and Ceres: evaluates a
// StateResidual on graph states or on states predicted from them, applies the
// chain rule through the prediction and maps tangent Jacobians onto the
// parameter blocks (quaternion blocks through TangentLift), or, for the
// engine's own linearisation, onto their tangent spaces (tangent_cost.hpp).
// Evaluation allocates nothing once a thread has evaluated its largest factor.
#pragma once

#include <ceres/cost_function.h>

#include <memory>
#include <vector>

#include "graph/tangent_cost.hpp"
#include "kestrel/motion_model.hpp"
#include "kestrel/state_residual.hpp"

namespace kestrel {

class StateCost final : public ceres::CostFunction, public TangentCost {
 public:
  /// One input state of the residual, made from one or two graph states
  /// (five parameter blocks each):
  /// - one base state, as it is (no predictor), or predicted to the
  ///   residual's time by a motion model's predictor;
  /// - two consecutive base states, interpolated at `alpha` in [0, 1]
  ///   (bodies without a motion model): p, v and the biases linearly, the
  ///   attitude from the nearer state.
  struct Slot {
    std::shared_ptr<const StatePredictor> predictor;  ///< nullptr: no prediction
    int bases = 1;       ///< 1, or 2 to interpolate
    double alpha = 0.0;  ///< weight of the second base state
  };

  /// A variable block after the states' (kestrel/variable.hpp).
  struct VariableSlot {
    int ambient = 0;        ///< values: a vector's dim, 4 for a rotation's quaternion
    bool rotation = false;  ///< tangent 3 through the right perturbation
  };

  /// `variables`: one per residual.VariableIds() entry (a VariableResidual's), in order.
  StateCost(std::shared_ptr<const StateResidual> residual, std::vector<Slot> slots,
            std::vector<VariableSlot> variables = {});

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;
  /// The same with tangent Jacobians (rows x 3 per block, the quaternion's
  /// right perturbation): no TangentLift.
  bool EvaluateTangent(double const* const* parameters, double* residuals,
                       double** jacobians) const override;

  const StateResidual& residual() const { return *residual_; }
  std::vector<Slot>& slots() { return slots_; }
  /// Total number of base states (the factor's parameter blocks / 5).
  int NumBases() const;

 private:
  bool EvaluateImpl(double const* const* parameters, double* residuals, double** jacobians,
                    bool tangent) const;

  std::shared_ptr<const StateResidual> residual_;
  std::vector<Slot> slots_;
  std::vector<VariableSlot> variables_;
};

}  // namespace kestrel
