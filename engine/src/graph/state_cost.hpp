// The single adapter between Kestrel factors and Ceres: evaluates a
// StateResidual on graph states or on states predicted from them, applies the
// chain rule through the prediction and maps tangent Jacobians onto the
// parameter blocks (quaternion blocks through TangentLift).
#pragma once

#include <ceres/cost_function.h>

#include <memory>
#include <vector>

#include "kestrel/motion_model.hpp"
#include "kestrel/state_residual.hpp"

namespace kestrel {

class StateCost final : public ceres::CostFunction {
 public:
  /// One input state of the residual: its graph state's five parameter
  /// blocks, and optionally a predictor from that state to the residual's time.
  struct Slot {
    std::shared_ptr<const StatePredictor> predictor;  ///< nullptr: the state itself
  };

  StateCost(std::shared_ptr<const StateResidual> residual, std::vector<Slot> slots);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  const StateResidual& residual() const { return *residual_; }
  std::vector<Slot>& slots() { return slots_; }

 private:
  std::shared_ptr<const StateResidual> residual_;
  std::vector<Slot> slots_;
};

}  // namespace kestrel
