// The estimator interface. The Session builds the graph and delivers events
// in time order (session.hpp); the estimator decides when and what to solve:
//
//   OnNewState(t)  a state at t exists for some body (with its followers), and
//                  every factor on data before t has been added;
//   Finish()       the data has ended and the last states and factors exist.
//
// Estimators: "batch" (batch_estimator.cpp: every state in one solve, started
// from a fixed-lag pass) and "fixed_lag" (fixed_lag_estimator.cpp: the window
// solved at each update, old states marginalised).
#pragma once

#include <memory>

#include "estimation/run_report.hpp"
#include "estimation/solution_health.hpp"
#include "evaluation/truth_track.hpp"
#include "graph/graph.hpp"
#include "io/trajectory_archive.hpp"
#include "kestrel/params.hpp"

namespace kestrel {

struct Pipeline;

/// What the session offers an estimator.
class EstimatorHost {
 public:
  virtual ~EstimatorHost() = default;
  virtual Graph& graph() = 0;
  virtual const Pipeline& pipeline() const = 0;
  /// Initial values for the states that have none yet (the first state of a
  /// body from truth or values, with its first-state prior; later ones
  /// predicted by the motion model or from truth).
  virtual void InitialiseNewStates() = 0;
  /// Each body's first state back at its initial value, and every later state
  /// set again from it (predicted by the motion model, or from truth with
  /// guess: truth): the dead-reckoned start.
  virtual void InitialiseFromFirstStates() = 0;
  /// Motion models re-linearise at the current estimate; true when any did.
  virtual bool Relinearize() = 0;
  /// Exact-time predictors re-linearised at the current estimate.
  virtual void RefreshPredictors() = 0;
  virtual const TruthTrack& truth(int body) const = 0;
  /// The values of the states before state_end[b] (per body) are final
  /// (marginalised): they go to the outputs and leave the graph, with the
  /// released factors before factor_end. Memory then stays flat on long runs.
  virtual void Retire(const std::vector<int>& state_end, std::size_t factor_end) = 0;
  /// A state of the body's real-time trajectory (as estimated while newest).
  virtual void RecordRealtime(int body, RecordedState s) = 0;
  virtual InstanceStats& stats(int instance) = 0;
  virtual std::vector<InstanceStats>& all_stats() = 0;
  virtual RunReport& report() = 0;
  virtual SolutionHealth& health() = 0;
};

class Estimator {
 public:
  virtual ~Estimator() = default;
  virtual void OnNewState(EstimatorHost& host, Time stamp) = 0;
  virtual void Finish(EstimatorHost& host) = 0;
  /// false once a factor can no longer be added on the state (marginalised).
  virtual bool Accepts(const StateRef& /*state*/) const { return true; }
  /// true when the run should stop reading (a diverged estimate).
  virtual bool Stopped() const { return false; }
};

/// From the validated `estimator` section.
std::unique_ptr<Estimator> MakeEstimator(const Pipeline& pipeline);

}  // namespace kestrel
