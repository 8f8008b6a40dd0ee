// What a run reports: per-instance counts, solves, fixed-lag updates and the
// health checks (the trajectories, with their metrics and consistency
// against truth, are in the session's TrajectoryArchive).
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "estimation/latency_histogram.hpp"
#include "estimation/solve_report.hpp"
#include "evaluation/flag_agreement.hpp"
#include "evaluation/trajectory_metrics.hpp"
#include "kestrel/nav_state.hpp"
#include "kestrel/variable.hpp"

namespace kestrel {

class SolutionHealth;

/// Counts for one factor instance (or a body's motion model or prior).
struct InstanceStats {
  std::string name;
  std::string plugin;
  std::string kind;  ///< "factor", "motion", "prior"
  long measurements = 0;  ///< seen on its topic
  long factors = 0;       ///< added to the graph
  long rejected = 0;      ///< by the chi-square gate
  std::map<std::string, long> skipped;  ///< reason -> count
  double chi2 = 0;        ///< sum of r^T r at the solution over active factors
  long dof = 0;           ///< sum of residual dimensions of active factors
};

/// Counts for one derived stream (streams:).
struct StreamStats {
  std::string name, plugin, input;
  long measurements = 0;  ///< read from the input
  long emitted = 0;
  std::map<std::string, long> dropped;  ///< reason -> count
  std::optional<FlagAgreementCounts> agreement;  ///< with streams.X.reference
};

/// A variable's estimate at the end of the run (kestrel/variable.hpp).
struct VariableEstimate {
  VariableInfo info;
  std::vector<double> value;    ///< ambient: a vector's values, a rotation's quaternion x y z w
  std::vector<double> initial;  ///< as declared
  std::vector<double> sigma;    ///< 1-sigma per tangent axis (empty: not computed)
};

struct RunReport {
  std::vector<VariableEstimate> variables;  ///< every declared variable, in file order
  /// Per variable (graph id): 1-sigma per tangent axis from the batch's marginal
  /// covariance, or a fixed-lag run's last update (empty: not computed, or fixed).
  std::vector<std::vector<double>> variable_sigmas;
  std::string estimator;  ///< "batch" or "fixed_lag"
  std::vector<SolveReport> solves;  ///< the final (batch) solves
  int initialisation_updates = 0;   ///< batch: fixed-lag updates of the initialisation pass
  std::string start;                ///< batch: the start its final solves went on from ("fixed_lag", "predict")
  double start_cost_fixed_lag = -1, start_cost_predict = -1;  ///< batch: final cost of the first solve from each start
  double initialisation_seconds = 0;
  LatencyHistogram update_seconds;  ///< fixed-lag: latency of the updates
  long marginalized_states = 0;
  long update_iterations = 0;  ///< fixed-lag: solver iterations over all updates
  std::map<std::string, double> update_seconds_by_part;  ///< fixed-lag: add, solve, gate, covariance, marginalize, relinearize
  long peak_graph_states = 0;   ///< most states held in the graph at once (all bodies)
  long peak_graph_factors = 0;  ///< most factors held at once (released ones included)
  long late_factors = 0;  ///< factors on states already marginalised (dropped, counted per instance)
  std::vector<InstanceStats> instances;
  std::vector<StreamStats> streams;
  std::map<std::string, std::map<std::string, long>> source_dropped;  ///< DataSource::Dropped at the end
  std::map<std::string, std::string> initial_notes;  ///< body -> how its first state was found (from: sensors)
  double wall_seconds = 0;
  double read_seconds = 0;
  long measurements = 0;
  Time first_stamp = 0, last_stamp = 0;
  std::vector<std::vector<NavState::Tangent>> sigmas;  ///< per body, per state (may be empty)
  std::string covariance_error;
  std::shared_ptr<SolutionHealth> health;
  bool stopped_early = false;  ///< diverged: reading stopped
};

}  // namespace kestrel
