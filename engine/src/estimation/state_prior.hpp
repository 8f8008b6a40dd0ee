// A Gaussian prior on selected components of one state:
// r = W (x [-] x0), W = diag(1/sigma) over the components with sigma > 0.
#pragma once

#include <vector>

#include "kestrel/nav_state.hpp"
#include "kestrel/state_residual.hpp"

namespace kestrel {

class StatePrior final : public StateResidual {
 public:
  /// sigmas: 15 values in tangent order; 0 leaves a component free.
  StatePrior(const NavState& x0, const NavState::Tangent& sigmas);
  int Dimension() const override { return static_cast<int>(rows_.size()); }
  int NumStates() const override { return 1; }
  bool Evaluate(const NavState* const* states, double* residual,
                double* const* jacobians) const override;

 private:
  NavState x0_;
  NavState::Tangent sigmas_;
  std::vector<int> rows_;  ///< tangent components with sigma > 0
};

}  // namespace kestrel
