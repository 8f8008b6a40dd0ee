#include <gtest/gtest.h>

#include "kestrel/so3.hpp"
#include "kestrel/testing/jacobian_check.hpp"
#include "small_solve.hpp"
#include "velocity/velocity_residual.hpp"

namespace kestrel::velocity {
namespace {

TEST(VelocityResidual, BodyFrameValue) {
  NavState x;
  x.q_WB = Eigen::Quaterniond(so3::Exp(Eigen::Vector3d(0, 0, M_PI / 2)));
  x.v_W = Eigen::Vector3d(0, 2, 0);  // moving along world y = body x
  const NavState* xs[] = {&x};
  Eigen::Vector3d r;
  VelocityResidual(Eigen::Vector3d(2, 0, 0), Eigen::Vector3d::Constant(0.1), true).Evaluate(xs, r.data(), nullptr);
  EXPECT_LT(r.norm(), 1e-12);
}

TEST(VelocityResidual, JacobiansMatchNumeric) {
  for (unsigned seed = 1; seed <= 6; ++seed)
    for (bool body : {true, false}) {
      auto c = testing::CheckJacobians(VelocityResidual(Eigen::Vector3d(1, -0.5, 0.2), Eigen::Vector3d(0.02, 0.03, 0.05), body),
                                       {testing::RandomState(seed)});
      EXPECT_TRUE(c.ok) << c.report;
    }
}

TEST(VelocityResidual, AloneRecoversTheVelocity) {
  auto x = test::SolveSmall({NavState()}, {{{0}, std::make_shared<VelocityResidual>(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d::Constant(0.02), false)}});
  EXPECT_LT((x[0].v_W - Eigen::Vector3d(1, 2, 3)).norm(), 1e-8);
}

}  // namespace
}  // namespace kestrel::velocity
