// Checks of every solve and of the solution it leaves (never a silently wrong
// answer): termination, cost growth, non-finite values, states past
// documented limits, biases far outside their priors, chi2/dof per factor
// instance, covariance. Findings are warnings or "diverged"; a diverged run
// ends with its own exit status (docs/pipeline.md, "estimator.health").
#pragma once

#include <limits>
#include <map>
#include <string>
#include <vector>

#include "estimation/solve_report.hpp"
#include "graph/graph.hpp"
#include "kestrel/params.hpp"

namespace kestrel {

struct BodyConfig;
struct InstanceStats;

struct HealthFinding {
  enum Level { kWarning, kDiverged } level = kWarning;
  std::string check;    ///< short id: "termination", "cost_growth", "non_finite", "speed", ...
  std::string subject;  ///< the stage, state or instance it concerns
  std::string message;  ///< full sentence for the console
  long count = 1;       ///< how often (repeated findings of one check and subject are merged)
};

class SolutionHealth {
 public:
  /// `limits`: validated HealthSchema() values; `bodies`: for the bias priors.
  SolutionHealth(const Params& limits, const std::vector<BodyConfig>& bodies);

  /// One solve: `stage` names it ("final solve 2", "update at 12.3 s", ...).
  /// `budgeted`: the solve had an iteration/time budget (fixed-lag updates), so
  /// NO_CONVERGENCE is counted, not reported each time.
  void CheckSolve(const std::string& stage, const SolveReport& r, bool budgeted = false);
  /// States [from, to) of every body (to == -1: to the end).
  void CheckStates(const Graph& g, const std::vector<int>& from, const std::vector<int>& to);
  /// The newest state of every body.
  void CheckNewest(const Graph& g);
  void CheckInstances(const std::vector<InstanceStats>& instances);
  /// The whole solution's fit: the chi2 of every instance summed, over the
  /// redundancy (residual dimensions minus `parameters`, the estimated
  /// tangent dimensions). Per-instance chi2/dof cannot see a wrong minimum:
  /// a motion model has about as many residuals as the states it moves, so
  /// its chi2/dof is near 0 at any solution. A warning above the limit.
  void CheckFit(const std::vector<InstanceStats>& instances, long parameters);
  void CheckCovariance(const std::string& error);
  /// The batch's two starts (initialization.compare_predict): a warning when
  /// their solves end more than 1 % apart in cost (more than one minimum in
  /// reach), unless the worse one fits past the `fit` limit (2 cost /
  /// redundancy): that start failed rather than found another minimum.
  void CheckStartDependence(double cost_fixed_lag, double cost_predict, long redundancy);
  /// Budgeted solves: how many ended NO_CONVERGENCE; a warning past the limit.
  void Finish();
  /// A plugin's doubt about its data (FactorContext::Warn).
  void Plausibility(const std::string& subject, const std::string& message) {
    Add(HealthFinding::kWarning, "plausibility", subject, message);
  }

  bool diverged() const;
  const std::vector<HealthFinding>& findings() const { return findings_; }
  long budget_hits() const { return budget_hits_; }
  long budgeted_solves() const { return budgeted_solves_; }
  /// CheckFit's figures (redundancy 0 and NaN before it ran).
  long redundancy() const { return redundancy_; }
  /// The `fit` check's limit (estimator.health.chi2_per_redundancy), and the
  /// least redundancy it is applied at (estimator.health.min_dof).
  double max_chi2_per_redundancy() const { return max_chi2_per_redundancy_; }
  long min_dof() const { return min_dof_; }
  double chi2_per_redundancy() const { return chi2_per_redundancy_; }
  /// "ok", "warnings" or "diverged".
  std::string Status() const;

 private:
  void Add(HealthFinding::Level level, const std::string& check, const std::string& subject, const std::string& message);
  void CheckState(const Graph& g, int body, int index);

  double max_speed_, max_position_, max_accel_bias_, max_gyro_bias_, bias_sigmas_;
  double chi2_low_, chi2_high_;
  long min_dof_;
  double budget_fraction_;
  double max_chi2_per_redundancy_;
  long redundancy_ = 0;
  double chi2_per_redundancy_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<Eigen::Vector3d> ba_sigma_, bg_sigma_;
  std::vector<HealthFinding> findings_;
  std::map<std::pair<std::string, std::string>, std::size_t> index_;
  long budget_hits_ = 0, budgeted_solves_ = 0;
};

/// The `estimator.health` section.
ParamSchema HealthSchema();

}  // namespace kestrel
