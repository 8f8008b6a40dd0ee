#include "estimation/estimator.hpp"

#include "estimation/batch_estimator.hpp"
#include "estimation/fixed_lag_estimator.hpp"
#include "pipeline/pipeline.hpp"

namespace kestrel {

std::unique_ptr<Estimator> MakeEstimator(const Pipeline& pipeline) {
  if (pipeline.estimator.String("type") == "fixed_lag")
    return std::make_unique<FixedLagEstimator>(pipeline);
  return std::make_unique<BatchEstimator>(pipeline);
}

}  // namespace kestrel
