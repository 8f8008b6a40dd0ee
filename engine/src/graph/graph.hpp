// The factor graph: state variables of every body (as Ceres parameter
// blocks) and factors (a StateCost, the states it touches, its loss, the
// instance it came from). Estimators read and solve it; it knows no sensor.
//
// States and factors keep their indices for the whole run. On long fixed-lag
// runs the oldest leave (RetireStates, RetireFactors) once marginalised and
// handed to the outputs, so that memory stays flat; indices before
// States(b).first() and FirstFactor() then refer to nothing.
#pragma once

#include <ceres/loss_function.h>

#include <array>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "graph/state_blocks.hpp"
#include "graph/state_cost.hpp"
#include "kestrel/factor_context.hpp"
#include "kestrel/variable.hpp"

namespace kestrel {

/// A variable beyond the states (kestrel/variable.hpp): one parameter block.
struct GraphVariable {
  VariableInfo info;
  int ambient = 0;                  ///< values in memory: dim for a vector, 4 for a rotation
  std::array<double, 9> value{};    ///< a vector's values, or a rotation's quaternion x y z w
  std::vector<double> initial;      ///< as declared (ambient values)
};

struct GraphFactor {
  std::unique_ptr<StateCost> cost;  ///< nullptr once released (marginalised by the fixed-lag smoother)
  std::vector<StateRef> states;   ///< the base graph states of the slots, in order (1 or 2 per slot)
  std::vector<int> variables;     ///< the variables after the states' blocks (VariableResidual::VariableIds)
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
    std::deque<StateBlocks> blocks;  ///< stable addresses; blocks[i] is state states.first() + i
    StateList states;
    Time first_stamp = 0;  ///< of the first state ever created
  };

  int AddBody(const std::string& name, bool position_only);
  StateRef AddState(int body, Time stamp, const NavState& guess);

  int NumBodies() const { return static_cast<int>(bodies_.size()); }

  /// Adds a variable with its initial value (ambient values); its id is its index.
  int AddVariable(VariableInfo info, const std::vector<double>& initial);
  int NumVariables() const { return static_cast<int>(variables_.size()); }
  GraphVariable& variable(int id) { return variables_.at(static_cast<std::size_t>(id)); }
  const GraphVariable& variable(int id) const { return variables_.at(static_cast<std::size_t>(id)); }
  const Body& body(int b) const { return bodies_.at(b); }
  StateBlocks& Blocks(const StateRef& s) { return BlocksOf(bodies_.at(s.body), s); }
  const StateBlocks& Blocks(const StateRef& s) const { return BlocksOf(const_cast<Body&>(bodies_.at(s.body)), s); }
  NavState Get(const StateRef& s) const { return Blocks(s).Get(); }
  void Set(const StateRef& s, const NavState& x) { Blocks(s).Set(x); }
  const StateList& States(int b) const { return bodies_.at(b).states; }

  /// The states of `body` before index `end` leave the graph (their blocks
  /// are freed; no factor still in use may touch them).
  void RetireStates(int body, std::size_t end);

  /// Tangent dimensions of every state created (15 each; 3 for a position-only body)
  /// and of every variable that is not fixed.
  long TangentDimension() const;

  /// Index of the last state of `body` with stamp <= t, or -1 when none
  /// was ever created before t. The index is below States(body).first()
  /// when that state has left the graph.
  int StateAtOrBefore(int body, Time t) const;

  void AddFactor(GraphFactor f) { factors_.push_back(std::move(f)); }
  /// The factors still in the graph, oldest first: factor(FirstFactor()) ...
  std::deque<GraphFactor>& factors() { return factors_; }
  const std::deque<GraphFactor>& factors() const { return factors_; }
  /// Factor by index (FirstFactor() <= i < NumFactors(), or a standing factor below).
  GraphFactor& factor(std::size_t i) { return i < first_factor_ ? standing_.at(i) : factors_.at(i - first_factor_); }
  /// Index of the oldest factor still in the graph.
  std::size_t FirstFactor() const { return first_factor_; }
  /// Factors created so far (the index the next one gets).
  std::size_t NumFactors() const { return first_factor_ + factors_.size(); }
  /// The oldest factors leave, as long as they were released (no cost) and
  /// their index is below `end`. A factor on variables alone (no state: a
  /// variable's prior) stands for the whole run: it moves aside (standing(),
  /// still reachable by factor(i)) instead of holding the others back.
  void RetireFactors(std::size_t end);
  /// Factors on variables alone that RetireFactors moved out of factors(), by index.
  std::map<std::size_t, GraphFactor>& standing() { return standing_; }

  /// The parameter blocks of a factor, five per base state, then one per variable.
  std::vector<double*> ParameterBlocks(const GraphFactor& f);
  /// Squared norm of the whitened residual at the current values (no loss);
  /// -1 when it cannot be evaluated or the factor was released.
  double SquaredResidual(const GraphFactor& f);

 private:
  static StateBlocks& BlocksOf(Body& b, const StateRef& s);

  std::vector<Body> bodies_;
  std::deque<GraphVariable> variables_;  ///< stable addresses
  std::deque<GraphFactor> factors_;
  std::map<std::size_t, GraphFactor> standing_;
  std::size_t first_factor_ = 0;
};

}  // namespace kestrel
