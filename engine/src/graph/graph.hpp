// The factor graph: state variables of every body (as Ceres parameter
// blocks) and factors (a StateCost, the states it touches, its loss, the
// instance it came from). Estimators read and solve it; it knows no sensor.
#pragma once

#include <ceres/loss_function.h>

#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "graph/state_blocks.hpp"
#include "graph/state_cost.hpp"
#include "kestrel/factor_context.hpp"

namespace kestrel {

struct GraphFactor {
  std::unique_ptr<StateCost> cost;  ///< nullptr once released (marginalised by the fixed-lag smoother)
  std::vector<StateRef> states;   ///< the base graph states of the slots, in order (1 or 2 per slot)
  std::vector<Time> slot_times;   ///< when each slot is evaluated (== state time if plain)
  int instance = -1;              ///< index into the session's instances
  ceres::LossFunction* loss = nullptr;  ///< not owned
  Time stamp = 0;
  double gate = 0;                ///< reject when r^T r exceeds this (0: no gate)
  bool rejected = false;          ///< by the gate
  std::string origin;             ///< measurement origin, for messages
};

class Graph {
 public:
  struct Body {
    std::string name;
    bool position_only = false;
    std::deque<StateBlocks> blocks;  ///< stable addresses
    std::vector<StateInfo> states;
  };

  int AddBody(const std::string& name, bool position_only);
  StateRef AddState(int body, Time stamp, const NavState& guess);

  int NumBodies() const { return static_cast<int>(bodies_.size()); }
  const Body& body(int b) const { return bodies_.at(b); }
  StateBlocks& Blocks(const StateRef& s) { return bodies_.at(s.body).blocks.at(s.index); }
  const StateBlocks& Blocks(const StateRef& s) const { return bodies_.at(s.body).blocks.at(s.index); }
  NavState Get(const StateRef& s) const { return Blocks(s).Get(); }
  void Set(const StateRef& s, const NavState& x) { Blocks(s).Set(x); }
  const std::vector<StateInfo>& States(int b) const { return bodies_.at(b).states; }

  /// Tangent dimensions of every state (15 each; 3 for a position-only body).
  long TangentDimension() const;

  /// Index of the last state of `body` with stamp <= t, or -1.
  int StateAtOrBefore(int body, Time t) const;

  void AddFactor(GraphFactor f) { factors_.push_back(std::move(f)); }
  std::vector<GraphFactor>& factors() { return factors_; }
  const std::vector<GraphFactor>& factors() const { return factors_; }

  /// The parameter blocks of a factor, five per base state.
  std::vector<double*> ParameterBlocks(const GraphFactor& f);
  /// Squared norm of the whitened residual at the current values (no loss);
  /// -1 when it cannot be evaluated or the factor was released.
  double SquaredResidual(const GraphFactor& f);

 private:
  std::vector<Body> bodies_;
  std::vector<GraphFactor> factors_;
};

}  // namespace kestrel
