// estimator: {type: batch}: every state of the run in one sparse solve. While
// the data is read, a fixed-lag pass (initialization: fixed_lag) keeps the
// newest states corrected, so each new state is predicted from a good
// estimate and the final solve starts from each state as it left the pass's
// window. The final solve applies the chi-square gate until the factor set is
// stable, and lets motion models re-linearise (relinearize_rounds). With
// initialization.compare_predict it first solves from both the pass's and the
// dead-reckoned start and goes on from the lower-cost solution.
#pragma once

#include <limits>
#include <memory>

#include "estimation/batch_smoother.hpp"
#include "estimation/estimator.hpp"
#include "estimation/fixed_lag_smoother.hpp"

namespace kestrel {

class BatchEstimator final : public Estimator {
 public:
  explicit BatchEstimator(const Pipeline& pipeline);
  void OnNewState(EstimatorHost& host, Time stamp) override;
  void Finish(EstimatorHost& host) override;
  bool Stopped() const override { return stopped_; }

 private:
  void Solve(EstimatorHost& host);
  /// Solves from the pass's estimate and from the dead-reckoned start; leaves
  /// the graph at the solution with the lower final cost.
  void ChooseStart(EstimatorHost& host);

  const Pipeline& pipeline_;
  std::unique_ptr<FixedLagSmoother> pass_;  ///< the initialisation pass (nullptr: predict)
  BatchSmoother smoother_;
  Time period_ = 0;
  Time next_update_ = std::numeric_limits<Time>::min();
  bool stopped_ = false;
};

}  // namespace kestrel
