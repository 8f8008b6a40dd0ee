#include <gtest/gtest.h>

#include "kestrel/so3.hpp"
#include "kestrel/testing/jacobian_check.hpp"
#include "orientation_prior/orientation_residual.hpp"
#include "small_solve.hpp"

namespace kestrel::orientation_prior {
namespace {

Eigen::MatrixXd Diag(double s, int n) { return Eigen::MatrixXd::Identity(n, n) / s; }

TEST(OrientationResidual, ZeroAtTheMeasuredAttitude) {
  NavState x = testing::RandomState(3);
  const NavState* xs[] = {&x};
  Eigen::Vector3d r3;
  OrientationResidual(x.q_WB, Diag(0.01, 3), false).Evaluate(xs, r3.data(), nullptr);
  EXPECT_LT(r3.norm(), 1e-9);
  Eigen::Vector2d r2;
  OrientationResidual(x.q_WB, Diag(0.01, 2), true).Evaluate(xs, r2.data(), nullptr);
  EXPECT_LT(r2.norm(), 1e-9);
}

TEST(OrientationResidual, FullIsTheRotationErrorInBodyAxes) {
  NavState x;
  x.q_WB = Eigen::Quaterniond(so3::FromRollPitchYaw(0.1, -0.2, 1.0));
  const Eigen::Vector3d d(0.01, -0.02, 0.03);
  const Eigen::Quaterniond z(x.R_WB() * so3::Exp(-d));  // x = z Exp(d)
  const NavState* xs[] = {&x};
  Eigen::Vector3d r;
  OrientationResidual(z, Diag(0.5, 3), false).Evaluate(xs, r.data(), nullptr);
  EXPECT_LT((r - d / 0.5).norm(), 1e-12);
}

TEST(OrientationResidual, RollPitchLeavesYawFreeAndMeasuresTilt) {
  NavState x;
  x.q_WB = Eigen::Quaterniond(so3::FromRollPitchYaw(0.1, -0.2, 1.0));
  const NavState* xs[] = {&x};
  Eigen::Vector2d r;
  // Another yaw, the same roll and pitch: no residual.
  OrientationResidual(Eigen::Quaterniond(so3::FromRollPitchYaw(0.1, -0.2, -2.5)), Diag(0.01, 2), true)
      .Evaluate(xs, r.data(), nullptr);
  EXPECT_LT(r.norm(), 1e-12);
  // A small tilt error of 0.01 rad about a horizontal body axis gives |r| = 0.01 / sigma.
  const Eigen::Vector3d axis = x.R_WB().transpose() * Eigen::Vector3d(1, 1, 0).normalized();  // horizontal
  const Eigen::Quaterniond z(x.R_WB() * so3::Exp(-0.01 * axis));
  OrientationResidual(z, Diag(0.02, 2), true).Evaluate(xs, r.data(), nullptr);
  EXPECT_NEAR(r.norm(), 0.5, 1e-4);
}

TEST(OrientationResidual, JacobiansMatchNumeric) {
  for (unsigned seed = 1; seed <= 8; ++seed)
    for (bool rp : {false, true}) {
      const NavState x = testing::RandomState(seed);
      // Measured attitude off by up to ~0.5 rad, so the Jacobian is tested away from zero error.
      const Eigen::Quaterniond z(x.R_WB() * so3::Exp(Eigen::Vector3d(0.3, -0.2, 0.35) * (seed % 3 + 1) / 3.0));
      Eigen::MatrixXd W = rp ? Eigen::MatrixXd(Eigen::Matrix2d{{40, 3}, {0, 55}}) : Eigen::MatrixXd(Eigen::Matrix3d{{40, 3, 0}, {0, 55, 1}, {0, 0, 20}});
      auto c = testing::CheckJacobians(OrientationResidual(z, W, rp), {x});
      EXPECT_TRUE(c.ok) << (rp ? "roll_pitch" : "full") << " seed " << seed << "\n" << c.report;
    }
}

TEST(OrientationResidual, AloneRecoversTheAttitude) {
  const Eigen::Quaterniond z(so3::FromRollPitchYaw(0.3, -0.4, 2.0));
  auto x = test::SolveSmall({NavState()}, {{{0}, std::make_shared<OrientationResidual>(z, Diag(0.01, 3), false)}});
  EXPECT_LT(z.angularDistance(x[0].q_WB), 1e-8);
}

}  // namespace
}  // namespace kestrel::orientation_prior
