#include <gtest/gtest.h>

#include "kestrel/so3.hpp"
#include "kestrel/testing/jacobian_check.hpp"
#include "position_prior/position_residual.hpp"
#include "small_solve.hpp"

namespace kestrel::position_prior {
namespace {

TEST(PositionResidual, ValueWithLeverArm) {
  NavState x;
  x.q_WB = Eigen::Quaterniond(so3::Exp(Eigen::Vector3d(0, 0, M_PI / 2)));
  x.p_W = Eigen::Vector3d(1, 2, 3);
  PositionResidual r(Eigen::Vector3d(1, 2.5, 3), Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0.1, 0.5, 1.0));
  const NavState* xs[] = {&x};
  Eigen::Vector3d res;
  ASSERT_TRUE(r.Evaluate(xs, res.data(), nullptr));
  // Lever arm (0.5, 0, 0) rotated by 90 deg about z is (0, 0.5, 0): measured exactly.
  EXPECT_LT(res.norm(), 1e-12);
}

TEST(PositionResidual, JacobiansMatchNumeric) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    PositionResidual r(Eigen::Vector3d(1, -2, 0.5), Eigen::Vector3d(0.1, -0.3, 0.2), Eigen::Vector3d(0.01, 0.2, 0.2));
    auto check = testing::CheckJacobians(r, {testing::RandomState(seed)});
    EXPECT_TRUE(check.ok) << check.report;
  }
}

// Issue 11: a clock offset as a variable, r = W (p + R l + v dt - z).
TEST(TimeOffsetPositionResidual, MovesThePointWithTheVelocityAndJacobiansMatchNumeric) {
  NavState x;
  x.p_W = Eigen::Vector3d(1, 2, 3);
  x.v_W = Eigen::Vector3d(2, 0, -1);
  TimeOffsetPositionResidual r(PositionResidual(Eigen::Vector3d(1.1, 2, 2.95), Eigen::Vector3d::Zero(),
                                                Eigen::Vector3d::Constant(0.1)),
                               0);
  const NavState* xs[] = {&x};
  const double dt = 0.05;
  const double* vs[] = {&dt};
  Eigen::Vector3d res;
  ASSERT_TRUE(r.Evaluate(xs, vs, res.data(), nullptr, nullptr));
  EXPECT_NEAR(res.norm(), 0.0, 1e-12);  // 50 ms at (2, 0, -1) m/s
  for (unsigned seed = 1; seed <= 4; ++seed) {
    TimeOffsetPositionResidual t(PositionResidual(Eigen::Vector3d(0.5, -1, 2), Eigen::Vector3d(0.2, -0.1, 0.3),
                                                  Eigen::Vector3d(0.1, 0.2, 0.3)),
                                 2);
    auto c = testing::CheckJacobians(t, {testing::RandomState(seed)}, {{VariableKind::kVector, {0.01 * seed}}});
    EXPECT_TRUE(c.ok) << c.report;
  }
}

// Issue 11: the measured point's lever arm as a variable.
TEST(LeverArmPositionResidual, JacobiansMatchNumericAbsoluteAndRelative) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    LeverArmPositionResidual absolute(
        PositionResidual(Eigen::Vector3d(0.5, -1, 2), Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0.2, 0.3)), 1);
    auto a = testing::CheckJacobians(absolute, {testing::RandomState(seed)},
                                     {{VariableKind::kVector, {0.3, -0.2, 0.1 * seed}}});
    EXPECT_TRUE(a.ok) << a.report;
    LeverArmPositionResidual relative(
        PositionResidual::Relative(Eigen::Vector3d(1, 2, -0.5), Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(0.1),
                                   true),
        0);
    auto b = testing::CheckJacobians(relative, {testing::RandomState(seed), testing::RandomState(seed + 50)},
                                     {{VariableKind::kVector, {-0.1, 0.4, 0.2}}});
    EXPECT_TRUE(b.ok) << b.report;
  }
}

TEST(PositionResidual, AloneRecoversThePositionAndRelativeModeTheOffset) {
  NavState x0;
  x0.p_W = Eigen::Vector3d(5, -3, 1);
  auto x = test::SolveSmall({x0}, {{{0}, std::make_shared<PositionResidual>(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d::Zero(),
                                                                            Eigen::Vector3d(0.01, 0.2, 0.2))}});
  EXPECT_LT((x[0].p_W - Eigen::Vector3d(1, 2, 3)).norm(), 1e-8);
  // Relative: body a measured 2 m above body b, b pinned by an absolute prior.
  NavState a, b;
  a.p_W = Eigen::Vector3d(4, 4, 4);
  auto y = test::SolveSmall(
      {a, b},
      {{{1}, std::make_shared<PositionResidual>(Eigen::Vector3d(1, 1, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(0.1))},
       {{0, 1}, std::make_shared<PositionResidual>(PositionResidual::Relative(Eigen::Vector3d(0, 0, 2), Eigen::Vector3d::Zero(),
                                                                              Eigen::Vector3d::Constant(0.1), false))}});
  EXPECT_LT((y[0].p_W - Eigen::Vector3d(1, 1, 2)).norm(), 1e-8);
}

TEST(PositionResidual, RelativeJacobiansMatchNumeric) {
  for (unsigned seed = 1; seed <= 5; ++seed)
    for (bool in_b : {false, true}) {
      auto r = PositionResidual::Relative(Eigen::Vector3d(0.3, -0.2, 2.0), Eigen::Vector3d(0.1, 0.05, -0.1),
                                          Eigen::Vector3d(0.1, 0.2, 0.3), in_b);
      auto c = testing::CheckJacobians(r, {testing::RandomState(seed), testing::RandomState(seed + 50)});
      EXPECT_TRUE(c.ok) << c.report;
    }
}

}  // namespace
}  // namespace kestrel::position_prior
