// The fixed-lag window's Levenberg-Marquardt solver: its termination tests are
// Ceres', applied to every evaluated step whether it is taken or not.
#include <gtest/gtest.h>

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>
#include <cmath>

#include "estimation/window_solver.hpp"

namespace kestrel {
namespace {

/// r = (big, x - target): a cost dominated by a part no step can change, so
/// that near the minimum the cost change of a step is below rounding.
class OffsetCost final : public ceres::SizedCostFunction<4, 3> {
 public:
  OffsetCost(double big, Eigen::Vector3d target) : big_(big), target_(target) {}
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    r[0] = big_;
    for (int i = 0; i < 3; ++i) r[1 + i] = p[0][i] - target_[i];
    if (J && J[0]) {
      Eigen::Map<Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> j(J[0]);
      j.setZero();
      j.bottomRows<3>().setIdentity();
    }
    return true;
  }

 private:
  double big_;
  Eigen::Vector3d target_;
};

BlockInfo Vector3Block(double* b) {
  BlockInfo bi;
  bi.data = b;
  bi.ambient = 3;
  bi.tangent = 3;
  return bi;
}

WindowSolverOptions Options() {
  WindowSolverOptions o;
  o.max_iterations = 50;
  o.function_tolerance = 1e-6;
  o.gradient_tolerance = 1e-12;
  o.parameter_tolerance = 1e-10;
  return o;
}

// Cost 5e15, the step's model decrease 1.5e-12: the trial cost equals the
// cost to rounding, so the step's ratio says "reject". Judged on taken steps
// only, the solver shrank its radius 17 times before stopping; Ceres (and
// this solver) stop at once: the cost changed by less than the tolerance.
TEST(WindowSolver, AStepBelowTheFunctionToleranceEndsTheSolveEvenWhenNotTaken) {
  OffsetCost cost(1e8, Eigen::Vector3d(1, 2, 3));
  Eigen::Vector3d x(1 + 1e-6, 2 - 1e-6, 3 + 1e-6);
  const Eigen::Vector3d start = x;
  std::vector<LinearTerm> terms(1);
  terms[0].cost = &cost;
  terms[0].blocks = {x.data()};
  WindowSolver solver;
  const SolveReport r = solver.Solve(terms, Vector3Block, Options());
  EXPECT_TRUE(r.usable);
  EXPECT_EQ(r.termination, "CONVERGENCE");
  EXPECT_EQ(r.message, "function tolerance reached");
  EXPECT_EQ(r.iterations, 1);
  EXPECT_LE((x - start).norm(), 2e-6);  // taken or not, nothing but a tolerance-sized move
  EXPECT_EQ(r.final_cost, r.initial_cost);
}

/// r = sin(x), componentwise: from x0 with tan x0 = 2 x0 the Gauss-Newton step
/// lands on -x0, at the same cost.
class SineCost final : public ceres::SizedCostFunction<3, 3> {
 public:
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    for (int i = 0; i < 3; ++i) r[i] = std::sin(p[0][i]);
    if (J && J[0]) {
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> j(J[0]);
      j.setZero();
      for (int i = 0; i < 3; ++i) j(i, i) = std::cos(p[0][i]);
    }
    return true;
  }
};

// A refused step whose trial cost equals the cost, but whose model promised a
// large decrease, is an overshoot: the radius shrinks and the solve goes on to
// the minimum (Ceres would stop there, at the start, reporting convergence).
TEST(WindowSolver, AnOvershootToTheSameCostShrinksTheRadiusInsteadOfEndingTheSolve) {
  double x0 = 1.1655;  // tan x = 2 x, by Newton's method
  for (int k = 0; k < 50; ++k) x0 -= (std::tan(x0) - 2 * x0) / (1 / (std::cos(x0) * std::cos(x0)) - 2);
  SineCost cost;
  Eigen::Vector3d x(x0, x0, x0);
  std::vector<LinearTerm> terms(1);
  terms[0].cost = &cost;
  terms[0].blocks = {x.data()};
  WindowSolver solver;
  const SolveReport r = solver.Solve(terms, Vector3Block, Options());
  EXPECT_GT(r.iterations, 1);
  EXPECT_LT(r.final_cost, 1e-6 * r.initial_cost) << r.message;
  EXPECT_LT(x.cwiseAbs().maxCoeff(), 1e-3);  // at the minimum sin x = 0 near the start
}

// The same cost with a visible offset: the solver takes the Gauss-Newton step
// to the minimum and ends by a tolerance, not by its iteration budget.
TEST(WindowSolver, ReachesTheMinimumOfALinearProblemAndEndsByATolerance) {
  OffsetCost cost(3.0, Eigen::Vector3d(1, 2, 3));
  Eigen::Vector3d x(-4, 7, 0.5);
  std::vector<LinearTerm> terms(1);
  terms[0].cost = &cost;
  terms[0].blocks = {x.data()};
  WindowSolver solver;
  const SolveReport r = solver.Solve(terms, Vector3Block, Options());
  EXPECT_EQ(r.termination, "CONVERGENCE") << r.message;
  EXPECT_LE(r.iterations, 3);
  EXPECT_NEAR((x - Eigen::Vector3d(1, 2, 3)).norm(), 0, 1e-9);
  EXPECT_NEAR(r.final_cost, 4.5, 1e-12);
}

}  // namespace
}  // namespace kestrel
