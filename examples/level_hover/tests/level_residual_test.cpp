// Tests of the example plugin with the SDK's shipped helpers.
#include <gtest/gtest.h>

#include "kestrel/so3.hpp"
#include "kestrel/testing/jacobian_check.hpp"
#include "level_residual.hpp"

namespace {

TEST(LevelResidual, IsPitchAndMinusRollForSmallTilts) {
  kestrel::NavState x;
  x.q_WB = Eigen::Quaterniond(kestrel::so3::FromRollPitchYaw(0.01, 0.02, 0.0));
  const kestrel::NavState* xs[] = {&x};
  double r[2];
  level_hover::LevelResidual(1.0).Evaluate(xs, r, nullptr);
  EXPECT_NEAR(r[0], 0.02, 1e-4);
  EXPECT_NEAR(r[1], -0.01, 1e-4);
}

TEST(LevelResidual, JacobianMatchesNumeric) {
  for (unsigned seed = 1; seed <= 8; ++seed) {
    auto c = kestrel::testing::CheckJacobians(level_hover::LevelResidual(0.035), {kestrel::testing::RandomState(seed)});
    EXPECT_TRUE(c.ok) << c.report;
  }
}

}  // namespace
