#include <gtest/gtest.h>

#include "hover/hover_residual.hpp"
#include "kestrel/flag_signal.hpp"
#include "kestrel/testing/jacobian_check.hpp"
#include "small_solve.hpp"

namespace kestrel::hover {
namespace {

TEST(HoverResidual, IsVelocityOverSigma) {
  NavState x;
  x.v_W = Eigen::Vector3d(0.01, -0.02, 0.03);
  const NavState* xs[] = {&x};
  Eigen::Vector3d r;
  HoverResidual(Eigen::Vector3d(0.01, 0.01, 0.1)).Evaluate(xs, r.data(), nullptr);
  EXPECT_TRUE(r.isApprox(Eigen::Vector3d(1, -2, 0.3)));
}

TEST(HoverResidual, JacobianMatchesNumeric) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    auto c = testing::CheckJacobians(HoverResidual(Eigen::Vector3d(0.01, 0.05, 0.1)), {testing::RandomState(seed)});
    EXPECT_TRUE(c.ok) << c.report;
  }
}

TEST(HoverResidual, AloneDrivesVelocityToZero) {
  NavState x0;
  x0.v_W = Eigen::Vector3d(1, -1, 0.5);
  auto x = test::SolveSmall({x0}, {{{0}, std::make_shared<HoverResidual>(Eigen::Vector3d::Constant(0.01))}});
  EXPECT_LT(x[0].v_W.norm(), 1e-8);
}

TEST(FlagSignal, IntervalsSettleAndStaleness) {
  const Time s = kNanosPerSecond;
  FlagSignal h(/*settle=*/s / 2, /*max_age=*/s);
  EXPECT_FALSE(h.On(0));
  h.Add(0, false);
  EXPECT_FALSE(h.On(s / 10));
  h.Add(1 * s, true);
  EXPECT_FALSE(h.On(1 * s + s / 4));  // settling
  h.Add(1 * s + s / 2, true);                // still hovering: the run started at 1 s
  EXPECT_TRUE(h.On(1 * s + s / 2));
  EXPECT_TRUE(h.On(2 * s));
  EXPECT_FALSE(h.On(3 * s));  // last sample 1.5 s old > max_age
  h.Add(3 * s, false);
  EXPECT_FALSE(h.On(3 * s));
  h.Add(4 * s, true);
  EXPECT_FALSE(h.On(4 * s + s / 10));  // a new run settles again
  EXPECT_TRUE(h.On(4 * s + s / 2));
  // A dropout longer than max_age ends the run: the next "on" settles again.
  h.Add(10 * s, true);
  EXPECT_FALSE(h.On(10 * s + s / 10));
  EXPECT_TRUE(h.On(10 * s + s / 2));
}

}  // namespace
}  // namespace kestrel::hover
