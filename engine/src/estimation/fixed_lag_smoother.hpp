// Fixed-lag smoothing over the graph: the smoother keeps the states of the
// last `window_s` seconds and the factors on them (window_solver.hpp solves them). Each update
// adds the graph's new factors, solves within a budget (iterations, time),
// applies the chi-square gate to the new factors, and marginalises the states
// that left the window into a dense prior on the states they connect to
// (marginalization.hpp), never dropping their information. It knows no sensor.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <set>
#include <map>
#include <unordered_map>
#include <vector>

#include "estimation/marginalization.hpp"
#include "estimation/solve_report.hpp"
#include "estimation/window_solver.hpp"
#include "graph/graph.hpp"
#include "kestrel/params.hpp"

namespace kestrel {

struct FixedLagOptions {
  double window_s = 3.0;      ///< states older than newest - window_s leave (a body's newest never does)
  /// The window reaches back at least to the min_epochs-th newest distinct
  /// stamp of the factors that count as epochs (SetEpochTest: measurement
  /// factors, not motion models or priors), but never beyond newest -
  /// max_window_s. With sparse absolute measurements (a fix every 10 s) a
  /// window of fewer than three leaves velocity and yaw to the marginal prior
  /// alone, linearised wherever the start put them (docs/pipeline.md 15.4).
  int min_epochs = 0;
  double max_window_s = 60.0;
  int max_iterations = 10;    ///< per update
  double max_time_s = 0.0;    ///< per update (0: no limit)
  double initial_trust_region_radius = 1e12;  ///< warm starts: nearly Gauss-Newton
  double function_tolerance = 0;  ///< relative cost change that ends an update; 0: the solver section's
  bool covariance = false;    ///< joint covariance of the bodies' newest states after each update
  bool release = false;       ///< free a factor's cost once it is marginalised (long runs: flat memory)
  int gate_rounds = 2;        ///< solves per update when the gate changes the factor set
  /// Per body: hold its newest state constant in an update. For bodies without
  /// a motion model, whose newest state has only the factors of measurements
  /// up to its own time (the rest arrive before the next state): free, it
  /// would wander along the directions they leave open.
  std::vector<bool> hold_newest;
};

class FixedLagSmoother {
 public:
  /// `solver`: validated SolverSchema() values (the tolerances).
  FixedLagSmoother(const Params& solver, FixedLagOptions options);
  ~FixedLagSmoother();

  /// Called for each graph factor as it leaves the window (marginalised, or
  /// at Finish): its instance, r^T r at that moment, its dimension, and
  /// whether the gate had rejected it (its information was then not used).
  using LeaveFn = std::function<void(const GraphFactor& f, double chi2, int dof, bool rejected)>;

  /// Adds the graph's factors not seen yet, solves the window ending at
  /// `newest`, gates the new factors, then marginalises the states older than
  /// newest - window_s.
  SolveReport Update(Graph& graph, Time newest, const LeaveFn& on_leave = nullptr);

  /// Which graph factors are measurement epochs for options.min_epochs (the
  /// estimator knows the instances' kinds). Without it, none is.
  void SetEpochTest(std::function<bool(const GraphFactor&)> is_epoch) { is_epoch_ = std::move(is_epoch); }
  bool HasEpochTest() const { return static_cast<bool>(is_epoch_); }

  /// The stamp before which states leave at an update ending at `newest`.
  Time Cutoff(Time newest) const;

  /// Reports every factor still in the window through `on_leave` (end of run).
  void Finish(Graph& graph, const LeaveFn& on_leave);

  /// True once the state was marginalised: no factor can be added on it.
  bool IsMarginalized(const StateRef& s) const;
  /// Index of the oldest state of `body` not marginalised (0 before any update).
  int FirstLive(int body) const {
    return body >= 0 && body < static_cast<int>(first_live_.size()) ? first_live_[body] : 0;
  }
  /// Graph factors before this index have been taken into the window (or dropped as late).
  std::size_t NextFactor() const { return next_factor_; }

  /// After an update with options.covariance: the joint tangent covariance
  /// of the variables beyond the states and every body's newest state (15
  /// columns per body; a position-only body contributes 3, its position), at
  /// the offsets of NewestCovarianceOffsets() (per body; -1: no state) and
  /// NewestVariableOffsets() (per estimated variable's block, its tangent
  /// columns). It is the marginal given everything up to the update: the
  /// window's factors and the prior of what left it. Empty when it could not
  /// be computed (message in covariance_error()).
  const Eigen::MatrixXd& NewestCovariance() const { return newest_cov_; }
  const std::vector<int>& NewestCovarianceOffsets() const { return newest_cov_offsets_; }
  const std::map<const double*, int>& NewestVariableOffsets() const { return newest_variable_offsets_; }
  const std::string& covariance_error() const { return cov_error_; }

  /// Index of the newest state of `body` that the last update estimated
  /// (the newest, or the one before it when the body's newest is held); -1: none.
  int NewestEstimated(int body) const;

  /// Where the updates' time went (s, summed over updates).
  struct Timing {
    double add = 0, solve = 0, gate = 0, covariance = 0, marginalize = 0;
    long iterations = 0;
  };
  const Timing& timing() const { return timing_; }

  long marginalized_states() const { return marginalized_states_; }
  long dropped_factors() const { return dropped_factors_; }  ///< on states already marginalised
  int window_states() const;
  int active_residual_blocks() const { return static_cast<int>(active_.size()); }

 private:
  struct Active {
    int factor = -1;  ///< graph factor index, or -1 for a marginal prior
    MarginalPrior* prior = nullptr;
    std::vector<StateRef> states;
  };
  void RegisterState(Graph& graph, const StateRef& s);
  void HoldNewest(Graph& graph);
  bool Held(int body) const;
  /// After a solve: each held newest state takes its predecessor's solved value.
  void CarryHeldForward(Graph& graph);
  void AddNewFactors(Graph& graph);
  SolveReport SolveWindow(Graph& graph);
  /// As Info, with the held states constant.
  BlockInfo SolveInfo(double* block) const;
  bool Gate(Graph& graph);
  void ComputeNewestCovariance(Graph& graph);
  void MarginalizeBefore(Graph& graph, Time cutoff, const LeaveFn& on_leave);
  /// Marginalises the (body, index) states of one stamp into a prior.
  void MarginalizeGroup(Graph& graph, const std::set<std::pair<int, int>>& leaving, const LeaveFn& on_leave);
  BlockInfo Info(double* block) const;
  std::vector<LinearTerm> Terms(Graph& graph, const std::vector<const Active*>& entries) const;

  FixedLagOptions options_;
  WindowSolverOptions solver_options_;
  WindowSolver window_solver_;
  std::vector<int> first_live_;     ///< per body: index of the oldest state not marginalised
  std::vector<int> registered_;     ///< per body: states whose blocks are in the problem
  std::vector<int> held_;           ///< per body: the state held constant (-1: none)
  std::size_t next_factor_ = 0;     ///< graph factors before this one are handled
  std::vector<Active> active_;
  std::vector<std::unique_ptr<MarginalPrior>> priors_;
  std::vector<int> fresh_;          ///< gated factors added in this update
  std::vector<int> rejected_live_;  ///< gated-out factors whose states are all live
  struct Owner {
    StateRef state;
    int block = 0;
    bool position_only = false;
  };
  std::unordered_map<const double*, Owner> owner_;
  std::map<double*, BlockInfo> variable_blocks_;  ///< the variables' blocks (kestrel/variable.hpp), kept for good
  std::function<bool(const GraphFactor&)> is_epoch_;
  std::set<Time> epochs_;  ///< the newest distinct epoch stamps (at most min_epochs kept)
  Eigen::MatrixXd newest_cov_;
  std::vector<int> newest_cov_offsets_;
  std::map<const double*, int> newest_variable_offsets_;
  std::string cov_error_;
  Timing timing_;
  long marginalized_states_ = 0;
  long dropped_factors_ = 0;
};

}  // namespace kestrel
