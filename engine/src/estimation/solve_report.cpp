#include "estimation/solve_report.hpp"

#include <ceres/problem.h>

#include <chrono>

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

ceres::Solver::Options CeresOptions(const Params& solver) {
  ceres::Solver::Options o;
  o.max_num_iterations = static_cast<int>(solver.Int("max_iterations"));
  o.function_tolerance = solver.Double("function_tolerance");
  o.gradient_tolerance = solver.Double("gradient_tolerance");
  o.parameter_tolerance = solver.Double("parameter_tolerance");
  o.linear_solver_type = LinearSolver(solver.String("linear_solver"));
  o.num_threads = static_cast<int>(solver.Int("num_threads"));
  o.initial_trust_region_radius = solver.Double("initial_trust_region_radius");
  o.minimizer_progress_to_stdout = solver.Bool("verbose");
  o.logging_type = solver.Bool("verbose") ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  return o;
}

SolveReport RunSolver(const ceres::Solver::Options& options, ceres::Problem* problem) {
  SolveReport r;
  if (problem->NumResidualBlocks() == 0) {
    r.usable = true;
    r.empty = true;
    return r;
  }
  auto t0 = std::chrono::steady_clock::now();
  ceres::Solver::Summary summary;
  ceres::Solve(options, problem, &summary);
  r.iterations = static_cast<int>(summary.iterations.size()) - 1;
  r.initial_cost = summary.initial_cost;
  r.final_cost = summary.final_cost;
  r.usable = summary.IsSolutionUsable();
  r.termination = ceres::TerminationTypeToString(summary.termination_type);
  r.message = summary.message;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace kestrel
