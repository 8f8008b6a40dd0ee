// Solves a small problem made of residuals on a few states with the engine's
// own Graph, StateCost and BatchSmoother: for "the factor alone recovers the
// quantity" tests of plugins.
#pragma once

#include <memory>
#include <vector>

#include "kestrel/nav_state.hpp"
#include "kestrel/state_residual.hpp"

namespace kestrel::test {

struct SmallFactor {
  std::vector<int> states;  ///< indices into the initial states
  std::shared_ptr<StateResidual> residual;
};

/// Solves from `initial`; returns the solved states. Unconstrained components
/// stay where they start (Levenberg-Marquardt damping).
std::vector<NavState> SolveSmall(const std::vector<NavState>& initial, const std::vector<SmallFactor>& factors);

}  // namespace kestrel::test
