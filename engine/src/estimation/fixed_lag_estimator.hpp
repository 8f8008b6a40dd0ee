// estimator: {type: fixed_lag}: online estimation. At each update (every new
// state, or every update.period_s) the FixedLagSmoother solves the window
// within its budget; the newest state of each body is recorded as estimated
// then (the real-time trajectory); each state that left the window goes to
// the outputs as it left (the smoothed trajectory) and then leaves the graph.
#pragma once

#include <chrono>
#include <deque>
#include <limits>

#include "estimation/estimator.hpp"
#include "estimation/fixed_lag_smoother.hpp"
#include "pipeline/pipeline.hpp"

namespace kestrel {

/// FixedLagOptions from the validated `estimator` section.
FixedLagOptions FixedLagOptionsFrom(const Pipeline& pipeline, bool release);

/// Counts each factor leaving the window in its instance's statistics
/// (chi2 and dof at that moment, or a gate rejection).
FixedLagSmoother::LeaveFn CountLeaving(EstimatorHost& host);

/// Gives `smoother` its epoch test, once: measurement factors (instances of
/// kind "factor") count, motion models and first-state priors do not.
void CountEpochs(EstimatorHost& host, FixedLagSmoother& smoother);

class FixedLagEstimator final : public Estimator {
 public:
  explicit FixedLagEstimator(const Pipeline& pipeline);
  void OnNewState(EstimatorHost& host, Time stamp) override;
  void Finish(EstimatorHost& host) override;
  bool Accepts(const StateRef& s) const override { return !smoother_.IsMarginalized(s); }
  bool Stopped() const override { return stopped_; }

 private:
  void Update(EstimatorHost& host, Time stamp);
  /// The newest state of each body, as estimated now, to the real-time trajectory.
  void RecordNewest(EstimatorHost& host);
  /// The variables' 1-sigma from the last update's marginal (options.covariance).
  void RecordVariableSigmas(EstimatorHost& host);
  /// The marginalised states leave the graph (to the outputs).
  void Retire(EstimatorHost& host);

  FixedLagSmoother smoother_;
  Time period_ = 0;
  Time next_update_ = std::numeric_limits<Time>::min();
  Time last_stamp_ = std::numeric_limits<Time>::min();
  bool pending_ = false;  ///< states created since the last update
  bool covariance_ = false;
  bool stopped_ = false;
  double relinearize_seconds_ = 0;
  std::vector<int> recorded_;  ///< per body: states recorded as real-time
};

}  // namespace kestrel
