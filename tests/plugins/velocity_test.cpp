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

namespace kestrel::velocity {
namespace {

// A sensor mounted at t_BS, rotated by R_BS, on a body turning at w_B: it
// measures R_BS^T (R^T v + w x t_BS) in its own axes.
TEST(VelocityResidual, SensorFrameWithLeverArmValue) {
  SensorFrame f;
  f.q_BS = Eigen::Quaterniond(so3::FromRollPitchYaw(M_PI / 2, 0, -M_PI / 2));
  f.t_BS = Eigen::Vector3d(0.4, -0.3, 0.5);
  NavState x;
  x.q_WB = Eigen::Quaterniond(so3::FromRollPitchYaw(0.05, -0.02, 0.7));
  x.v_W = x.R_WB() * Eigen::Vector3d(1.5, 0, 0);  // forward at 1.5 m/s
  const Eigen::Vector3d w(0, 0, 0.8);            // turning left
  // The sensor point's velocity, body frame: (1.5, 0, 0) + (0, 0, 0.8) x (0.4, -0.3, 0.5) = (1.74, 0.32, 0).
  const Eigen::Vector3d z = f.R_BS().transpose() * Eigen::Vector3d(1.74, 0.32, 0);
  const NavState* xs[] = {&x};
  Eigen::Vector3d r;
  VelocityResidual(z, Eigen::Matrix3d::Identity() * 50, true, f, w).Evaluate(xs, r.data(), nullptr);
  EXPECT_LT(r.norm(), 1e-12);
  // In the world frame, the same point: v_W + R (w x t).
  VelocityResidual(x.R_WB() * Eigen::Vector3d(1.74, 0.32, 0), Eigen::Matrix3d::Identity() * 50, false, SensorFrame{} , Eigen::Vector3d::Zero())
      .Evaluate(xs, r.data(), nullptr);
  EXPECT_GT(r.norm(), 1.0);  // without the lever arm the measurement disagrees
  SensorFrame lever_only;
  lever_only.t_BS = f.t_BS;
  VelocityResidual(x.R_WB() * Eigen::Vector3d(1.74, 0.32, 0), Eigen::Matrix3d::Identity() * 50, false, lever_only, w)
      .Evaluate(xs, r.data(), nullptr);
  EXPECT_LT(r.norm(), 1e-12);
}

TEST(VelocityResidual, SensorFrameJacobiansMatchNumeric) {
  SensorFrame f;
  f.q_BS = Eigen::Quaterniond(so3::FromRollPitchYaw(0.3, -1.1, 2.0));
  f.t_BS = Eigen::Vector3d(0.4, -0.3, 0.5);
  const Eigen::Matrix3d W{{30, 2, 0}, {0, 40, -3}, {0, 0, 25}};
  for (unsigned seed = 1; seed <= 6; ++seed)
    for (bool body : {true, false}) {
      SensorFrame g = f;
      if (!body) g.q_BS = Eigen::Quaterniond::Identity();
      auto c = testing::CheckJacobians(VelocityResidual(Eigen::Vector3d(1, -0.5, 0.2), W, body, g, Eigen::Vector3d(0.1, -0.4, 0.9)),
                                       {testing::RandomState(seed)});
      EXPECT_TRUE(c.ok) << c.report;
    }
}

}  // namespace
}  // namespace kestrel::velocity
