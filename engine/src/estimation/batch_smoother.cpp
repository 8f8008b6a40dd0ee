#include "estimation/batch_smoother.hpp"

#include <ceres/covariance.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace kestrel {

namespace {
ceres::LinearSolverType LinearSolver(const std::string& s) {
  if (s == "sparse_schur") return ceres::SPARSE_SCHUR;
  if (s == "dense_qr") return ceres::DENSE_QR;
  if (s == "dense_normal_cholesky") return ceres::DENSE_NORMAL_CHOLESKY;
  if (s == "iterative_schur") return ceres::ITERATIVE_SCHUR;
  if (s == "cgnr") return ceres::CGNR;
  return ceres::SPARSE_NORMAL_CHOLESKY;
}
}  // namespace

BatchSmoother::BatchSmoother(const Params& solver) {
  options_.max_num_iterations = static_cast<int>(solver.Int("max_iterations"));
  options_.function_tolerance = solver.Double("function_tolerance");
  options_.gradient_tolerance = solver.Double("gradient_tolerance");
  options_.parameter_tolerance = solver.Double("parameter_tolerance");
  options_.linear_solver_type = LinearSolver(solver.String("linear_solver"));
  options_.num_threads = static_cast<int>(solver.Int("num_threads"));
  options_.minimizer_progress_to_stdout = solver.Bool("verbose");
  options_.logging_type = solver.Bool("verbose") ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
}

void BatchSmoother::Build(Graph& graph, const RoleOf* role) {
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_ = std::make_unique<ceres::Problem>(po);
  for (auto& f : graph.factors()) {
    if (f.rejected) continue;
    if (role) {
      bool any_variable = false, any_excluded = false;
      for (const auto& st : f.states) {
        const Role r = (*role)(st);
        any_variable = any_variable || r == Role::kVariable;
        any_excluded = any_excluded || r == Role::kExcluded;
      }
      if (!any_variable || any_excluded) continue;
    }
    std::vector<double*> blocks = graph.ParameterBlocks(f);
    problem_->AddResidualBlock(f.cost.get(), f.loss, blocks);
  }
  for (int b = 0; b < graph.NumBodies(); ++b) {
    const bool position_only = graph.body(b).position_only;
    for (const auto& s : graph.States(b)) {
      StateBlocks& blocks = graph.Blocks(s.ref);
      if (!problem_->HasParameterBlock(blocks.q)) continue;
      problem_->SetManifold(blocks.q, &manifold_);
      if (role && (*role)(s.ref) != Role::kVariable) {
        for (int k = 0; k < StateBlocks::kNumBlocks; ++k) problem_->SetParameterBlockConstant(blocks.Block(k));
      } else if (position_only) {
        for (int k : {0, 2, 3, 4}) problem_->SetParameterBlockConstant(blocks.Block(k));
      }
    }
  }
}

SolveReport BatchSmoother::Solve(Graph& graph) {
  Build(graph);
  return Run(options_);
}

SolveReport BatchSmoother::SolveSubset(Graph& graph, const RoleOf& role, int max_iterations) {
  Build(graph, &role);
  ceres::Solver::Options options = options_;
  options.max_num_iterations = max_iterations;
  options.minimizer_progress_to_stdout = false;
  options.logging_type = ceres::SILENT;
  return Run(options);
}

SolveReport BatchSmoother::Run(const ceres::Solver::Options& options) {
  auto t0 = std::chrono::steady_clock::now();
  ceres::Solver::Summary summary;
  ceres::Solve(options, problem_.get(), &summary);
  SolveReport r;
  r.iterations = static_cast<int>(summary.iterations.size()) - 1;
  r.initial_cost = summary.initial_cost;
  r.final_cost = summary.final_cost;
  r.usable = summary.IsSolutionUsable();
  r.termination = ceres::TerminationTypeToString(summary.termination_type);
  r.message = summary.message;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::vector<std::vector<NavState::Tangent>> BatchSmoother::MarginalSigmas(Graph& graph,
                                                                         std::string* error) {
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
  return out;
}

}  // namespace kestrel
