// What the engine offers a plugin while it turns measurements into factors.
#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "kestrel/measurement.hpp"
#include "kestrel/nav_state.hpp"
#include "kestrel/state_residual.hpp"
#include "kestrel/time.hpp"

namespace kestrel {

/// A state variable of the graph: the `index`-th state of body `body`.
struct StateRef {
  int body = -1;
  int index = -1;
  bool operator==(const StateRef& o) const { return body == o.body && index == o.index; }
};

/// A state variable and its time.
struct StateInfo {
  StateRef ref;
  Time stamp = 0;
};

/// The states of a body, in time order, indexed by StateRef::index. size() is
/// the number created so far; the oldest may have left the graph (the
/// fixed-lag estimator hands marginalised states to the outputs and forgets
/// them, so that memory stays flat on long runs): those before first() are
/// gone, and iteration (begin/end, front) covers the states from first() on.
class StateList {
 public:
  std::size_t size() const { return first_ + items_.size(); }
  /// Index of the oldest state still in the graph.
  std::size_t first() const { return first_; }
  /// No state in the graph.
  bool empty() const { return items_.empty(); }
  /// The state of index i (first() <= i < size()); throws std::out_of_range otherwise.
  const StateInfo& operator[](std::size_t i) const {
    if (i < first_ || i >= size())
      throw std::out_of_range("state index " + std::to_string(i) + " outside [" + std::to_string(first_) + ", " +
                              std::to_string(size()) + ")");
    return items_[i - first_];
  }
  const StateInfo& front() const { return items_.front(); }
  const StateInfo& back() const { return items_.back(); }
  std::deque<StateInfo>::const_iterator begin() const { return items_.begin(); }
  std::deque<StateInfo>::const_iterator end() const { return items_.end(); }

  void push_back(const StateInfo& s) { items_.push_back(s); }
  /// The oldest state leaves.
  void pop_front() {
    items_.pop_front();
    ++first_;
  }

 private:
  std::deque<StateInfo> items_;
  std::size_t first_ = 0;
};

/// Passed to plugins by the engine; valid only during the call it is passed to.
class FactorContext {
 public:
  virtual ~FactorContext() = default;

  /// Adds `residual` evaluated on the states of `bodies` (body ids, in the
  /// residual's state order) at time `stamp`. The engine associates the time
  /// with the graph's states as the factor instance is configured: exactly
  /// (the motion model predicts the state at `stamp` from the state before
  /// it; the default) or at the nearest state. It applies the instance's
  /// robust loss and chi-square gate and counts the factor in the summary.
  /// `measurement` is the measurement the factor comes from (for messages
  /// and counts); it may be nullptr for factors not tied to one.
  virtual void AddAt(Time stamp, const std::vector<int>& bodies,
                     std::unique_ptr<StateResidual> residual,
                     const Measurement* measurement) = 0;

  /// Adds `residual` on explicit graph states (in the residual's state order).
  virtual void AddOn(const std::vector<StateRef>& states,
                     std::unique_ptr<StateResidual> residual,
                     const Measurement* measurement) = 0;

  /// Counts a measurement that produced no factor, with the reason (shown in
  /// the run summary). Measurements are never dropped silently.
  virtual void Skip(const Measurement& measurement, const std::string& reason) = 0;

  /// Current estimate of a state: while data is read, its guess or the
  /// result of the last incremental-initialisation solve; after a solve, the solution.
  virtual NavState Estimate(const StateRef& state) const = 0;

  /// States of a body created so far, in time order (the oldest may have
  /// left the graph: StateList::first()).
  virtual const StateList& States(int body) const = 0;

  /// Id of a body by name, or -1.
  virtual int BodyId(const std::string& name) const = 0;

  /// A doubt about the data that is not an error (gyro rates that look like
  /// deg/s, a specific force far from g): a health warning of the run
  /// (check `plausibility`, subject the calling instance), printed and in
  /// summary.json; `--strict` fails on it. Say what was seen and what to check.
  virtual void Warn(const std::string& message) = 0;

  /// The angular rate (rad/s, body frame) of a body at time t from its motion
  /// model (MotionModel::AngularRate at the current estimate of the state
  /// before t); empty when the body has no motion model that knows it or t is
  /// outside its data.
  virtual std::optional<Eigen::Vector3d> AngularRate(int body, Time t) const = 0;

  /// The current estimate of a variable (VariableInfo::id, as in
  /// FactorSetup::variables): a vector's dim values, a rotation's quaternion
  /// x y z w. For what a plugin needs outside a residual (a motion model's
  /// predictions, a re-linearisation test); residuals get the values from the
  /// solver. Throws kestrel::Error for an id that does not exist.
  virtual std::vector<double> VariableValue(int id) const = 0;
};

}  // namespace kestrel
