#include "estimation/batch_smoother.hpp"

#include <ceres/covariance.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace kestrel {

BatchSmoother::BatchSmoother(const Params& solver) : options_(CeresOptions(solver)) {}

void BatchSmoother::Build(Graph& graph) {
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_ = std::make_unique<ceres::Problem>(po);
  for (auto& f : graph.factors()) {
    if (f.rejected || !f.cost) continue;
    std::vector<double*> blocks = graph.ParameterBlocks(f);
    problem_->AddResidualBlock(f.cost.get(), f.loss, blocks);
  }
  for (int b = 0; b < graph.NumBodies(); ++b) {
    const bool position_only = graph.body(b).position_only;
    for (const auto& s : graph.States(b)) {
      StateBlocks& blocks = graph.Blocks(s.ref);
      if (!problem_->HasParameterBlock(blocks.q)) continue;
      problem_->SetManifold(blocks.q, &manifold_);
      if (position_only) {
        for (int k : {0, 2, 3, 4}) problem_->SetParameterBlockConstant(blocks.Block(k));
      }
    }
  }
  for (int id = 0; id < graph.NumVariables(); ++id) {
    GraphVariable& v = graph.variable(id);
    if (!problem_->HasParameterBlock(v.value.data())) continue;
    if (v.info.kind == VariableKind::kRotation) problem_->SetManifold(v.value.data(), &manifold_);
    if (v.info.fixed) problem_->SetParameterBlockConstant(v.value.data());
  }
}

namespace {
/// Ends a solve early (as USER_SUCCESS: the estimate is usable) when `stop` says so.
class StopWhen final : public ceres::IterationCallback {
 public:
  explicit StopWhen(const BatchSmoother::StopFn& stop) : stop_(stop) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    return stop_(s.iteration, s.cost) ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  const BatchSmoother::StopFn& stop_;
};
}  // namespace

SolveReport BatchSmoother::Solve(Graph& graph, const StopFn& stop) {
  Build(graph);
  if (!stop) return RunSolver(options_, problem_.get());
  ceres::Solver::Options o = options_;
  StopWhen callback(stop);
  o.callbacks.push_back(&callback);
  return RunSolver(o, problem_.get());
}

std::vector<std::vector<NavState::Tangent>> BatchSmoother::MarginalSigmas(
    Graph& graph, std::string* error, std::vector<std::vector<double>>* variable_sigmas) {
  std::vector<std::vector<NavState::Tangent>> out(graph.NumBodies());
  if (!problem_) {
    *error = "no problem solved";
    return {};
  }
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::SPARSE_QR;
  co.num_threads = options_.num_threads;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (int b = 0; b < graph.NumBodies(); ++b)
    for (const auto& s : graph.States(b)) {
      StateBlocks& blocks = graph.Blocks(s.ref);
      for (int k = 0; k < StateBlocks::kNumBlocks; ++k) {
        double* blk = blocks.Block(k);
        if (problem_->HasParameterBlock(blk) && !problem_->IsParameterBlockConstant(blk))
          pairs.emplace_back(blk, blk);
      }
    }
  auto estimated = [&](double* blk) { return problem_->HasParameterBlock(blk) && !problem_->IsParameterBlockConstant(blk); };
  for (int id = 0; id < graph.NumVariables(); ++id) {
    double* blk = graph.variable(id).value.data();
    if (estimated(blk)) pairs.emplace_back(blk, blk);
  }
  if (!cov.Compute(pairs, problem_.get())) {
    *error = "the marginal covariance could not be computed (the problem is rank deficient: some state is not constrained)";
    return {};
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int b = 0; b < graph.NumBodies(); ++b)
    for (const auto& s : graph.States(b)) {
      StateBlocks& blocks = graph.Blocks(s.ref);
      NavState::Tangent sig = NavState::Tangent::Constant(nan);
      for (int k = 0; k < StateBlocks::kNumBlocks; ++k) {
        double* blk = blocks.Block(k);
        if (!problem_->HasParameterBlock(blk) || problem_->IsParameterBlockConstant(blk)) continue;
        double c[9];
        cov.GetCovarianceBlockInTangentSpace(blk, blk, c);
        for (int i = 0; i < 3; ++i) sig[3 * k + i] = std::sqrt(std::max(0.0, c[4 * i]));
      }
      out[b].push_back(sig);
    }
  if (variable_sigmas) {
    variable_sigmas->assign(static_cast<std::size_t>(graph.NumVariables()), {});
    for (int id = 0; id < graph.NumVariables(); ++id) {
      GraphVariable& v = graph.variable(id);
      if (!estimated(v.value.data())) continue;
      const int n = v.info.dim;
      std::vector<double> c(static_cast<std::size_t>(n * n));
      cov.GetCovarianceBlockInTangentSpace(v.value.data(), v.value.data(), c.data());
      for (int i = 0; i < n; ++i) (*variable_sigmas)[id].push_back(std::sqrt(std::max(0.0, c[(n + 1) * i])));
    }
  }
  return out;
}

}  // namespace kestrel
