// The prior of a `variables:` entry: its value and numeric Jacobians for a vector
// and a rotation (right perturbation), and that the Jacobian check catches a wrong one.
#include <gtest/gtest.h>

#include "graph/variable_prior.hpp"
#include "kestrel/so3.hpp"
#include "kestrel/testing/jacobian_check.hpp"

namespace kestrel {
namespace {

TEST(VariablePrior, VectorIsTheWhitenedDifference) {
  VariablePrior p(0, VariableKind::kVector, {1, 2}, {0.5, 2});
  const double x[] = {2, 0};
  const double* vs[] = {x};
  double r[2];
  ASSERT_TRUE(p.Evaluate(nullptr, vs, r, nullptr, nullptr));
  EXPECT_DOUBLE_EQ(r[0], 2.0);
  EXPECT_DOUBLE_EQ(r[1], -1.0);
  auto c = testing::CheckJacobians(p, {}, {{VariableKind::kVector, {0.3, -4}}});
  EXPECT_TRUE(c.ok) << c.report;
}

TEST(VariablePrior, RotationJacobianMatchesNumericFarFromTheMean) {
  const Eigen::Quaterniond mean(so3::FromRollPitchYaw(0.1, -0.2, 0.3));
  VariablePrior p(0, VariableKind::kRotation, {mean.x(), mean.y(), mean.z(), mean.w()}, {0.01, 0.02, 0.05});
  for (const Eigen::Vector3d& rpy : {Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(0.5, 0.4, -1.0),
                                     Eigen::Vector3d(-1.2, 0.3, 2.5)}) {
    const Eigen::Quaterniond q(so3::FromRollPitchYaw(rpy.x(), rpy.y(), rpy.z()));
    auto c = testing::CheckJacobians(p, {}, {{VariableKind::kRotation, {q.x(), q.y(), q.z(), q.w()}}});
    EXPECT_TRUE(c.ok) << c.report;
  }
  // At the mean the residual is zero.
  const double m[] = {mean.x(), mean.y(), mean.z(), mean.w()};
  const double* vs[] = {m};
  double r[3];
  ASSERT_TRUE(p.Evaluate(nullptr, vs, r, nullptr, nullptr));
  EXPECT_NEAR(Eigen::Vector3d(r[0], r[1], r[2]).norm(), 0.0, 1e-12);
}

// r = 2 b with the Jacobian wrongly given as 1: the check must fail on the variable.
class WrongVariableJacobian final : public VariableResidual {
 public:
  WrongVariableJacobian() : VariableResidual({0}) {}
  int Dimension() const override { return 1; }
  int NumStates() const override { return 1; }
  bool Evaluate(const NavState* const* x, const double* const* v, double* r, double* const* J,
                double* const* Jv) const override {
    r[0] = 2 * v[0][0] + x[0]->p_W.x();
    if (J && J[0]) {
      Eigen::Map<Eigen::Matrix<double, 1, NavState::kTangentDim>> j(J[0]);
      j.setZero();
      j(NavState::kP) = 1;
    }
    if (Jv && Jv[0]) Jv[0][0] = 1.0;
    return true;
  }
};

TEST(VariableJacobianCheck, CatchesAWrongVariableJacobian) {
  auto c = testing::CheckJacobians(WrongVariableJacobian(), {testing::RandomState(1)}, {{VariableKind::kVector, {0.5}}});
  EXPECT_FALSE(c.ok);
  EXPECT_NE(c.report.find("variable 0: max relative error"), std::string::npos) << c.report;
  EXPECT_NE(c.report.find("FAILS"), std::string::npos) << c.report;
}

}  // namespace
}  // namespace kestrel
