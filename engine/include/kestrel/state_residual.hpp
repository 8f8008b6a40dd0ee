// The one interface every factor implements: a whitened residual on the
// states of one or more bodies, with Jacobians in the tangent space.
//
// Plugins never see Ceres parameter blocks. The engine decides which states a
// residual is evaluated on: states of the graph, or states predicted at a
// measurement's own time by the body's motion model (exact-time association).
// It applies the chain rule through the prediction and maps tangent Jacobians
// onto the parameter blocks.
#pragma once

#include <string>
#include <vector>

#include "kestrel/nav_state.hpp"

namespace kestrel {

class StateResidual {
 public:
  virtual ~StateResidual() = default;

  /// Number of residuals (rows). Constant over the object's life.
  virtual int Dimension() const = 0;

  /// Number of states the residual depends on (1 for a prior, 2 for a factor
  /// between two states or two bodies). Constant over the object's life.
  virtual int NumStates() const = 0;

  /// Evaluates the whitened residual r (Dimension() values) on `states`
  /// (NumStates() pointers, in the order the factor was added with).
  ///
  /// `jacobians` is nullptr when no Jacobian is wanted; otherwise
  /// jacobians[k] is nullptr or points to a row-major Dimension() x 15 matrix
  /// to fill with d r / d (tangent of states[k]) in NavState's tangent order.
  ///
  /// Returns false when the residual cannot be evaluated at these states
  /// (the solver then shortens its step). Never throws.
  virtual bool Evaluate(const NavState* const* states, double* residual,
                        double* const* jacobians) const = 0;

  /// The variables (kestrel/variable.hpp) the residual also depends on, by id;
  /// none for a residual on states only. A residual with variables derives
  /// from VariableResidual, which gives its own Evaluate with them.
  virtual const std::vector<int>& VariableIds() const {
    static const std::vector<int> kNone;
    return kNone;
  }
};

}  // namespace kestrel
