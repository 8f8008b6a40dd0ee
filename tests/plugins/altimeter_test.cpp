#include <gtest/gtest.h>

#include "altimeter/altimeter_residual.hpp"
#include "kestrel/so3.hpp"
#include "kestrel/testing/jacobian_check.hpp"
#include "small_solve.hpp"

namespace kestrel::altimeter {
namespace {

using Model = AltimeterResidual::Model;

TEST(AltimeterResidual, ElevationAndRangeFinderValues) {
  NavState x;
  x.p_W = Eigen::Vector3d(1, 2, 3);
  x.q_WB = Eigen::Quaterniond(so3::Exp(Eigen::Vector3d(0.3, 0, 0)));  // rolled 0.3 rad
  const NavState* xs[] = {&x};
  double r;
  Model m;
  m.reference_height = 0.5;
  AltimeterResidual(2.5, 1.0, m).Evaluate(xs, &r, nullptr);
  EXPECT_NEAR(r, 0.0, 1e-12);
  m.range_finder = true;
  AltimeterResidual(2.5 / std::cos(0.3), 1.0, m).Evaluate(xs, &r, nullptr);
  EXPECT_NEAR(r, 0.0, 1e-12);
  Model ned;
  ned.up = Eigen::Vector3d(0, 0, -1);
  x.p_W.z() = -3;  // 3 m up in NED
  AltimeterResidual(3.0, 1.0, ned).Evaluate(xs, &r, nullptr);
  EXPECT_NEAR(r, 0.0, 1e-12);
}

TEST(AltimeterResidual, JacobiansMatchNumeric) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    Model m;
    m.lever_arm = Eigen::Vector3d(0.1, -0.05, -0.2);
    m.reference_height = 0.3;
    auto c = testing::CheckJacobians(AltimeterResidual(2.0, 0.1, m), {testing::RandomState(seed)});
    EXPECT_TRUE(c.ok) << c.report;
    m.range_finder = true;
    NavState x = testing::RandomState(seed);
    x.q_WB = Eigen::Quaterniond(so3::Exp(Eigen::Vector3d(0.2, -0.3, 0.5 * seed)));  // tilt < 78 deg
    auto d = testing::CheckJacobians(AltimeterResidual(2.0, 0.1, m), {x});
    EXPECT_TRUE(d.ok) << d.report;
  }
}

// The plugin's own variable (an unknown reference height): the residual is the altimeter's
// at that reference, and its variable Jacobian matches numeric differentiation in both modes.
TEST(ReferenceHeightResidual, IsTheAltimeterAtTheVariablesReference) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    for (bool range_finder : {false, true}) {
      Model m;
      m.lever_arm = Eigen::Vector3d(0.1, -0.05, -0.2);
      m.range_finder = range_finder;
      NavState x = testing::RandomState(seed);
      x.q_WB = Eigen::Quaterniond(so3::Exp(Eigen::Vector3d(0.2, -0.3, 0.5 * seed)));
      const double h0 = 0.4 * seed - 1.0;
      const ReferenceHeightResidual with_variable(AltimeterResidual(2.0, 0.1, m), 0);
      auto c = testing::CheckJacobians(with_variable, {x}, {{VariableKind::kVector, {h0}}});
      EXPECT_TRUE(c.ok) << c.report;
      m.reference_height = h0;
      const NavState* xs[] = {&x};
      const double v[] = {h0};
      const double* vs[] = {v};
      double known = 0, estimated = 1;
      AltimeterResidual(2.0, 0.1, m).Evaluate(xs, &known, nullptr);
      with_variable.Evaluate(xs, vs, &estimated, nullptr, nullptr);
      EXPECT_NEAR(known, estimated, 1e-12);
    }
  }
}

TEST(AltimeterResidual, AloneRecoversTheHeightOnly) {
  NavState x0;
  x0.p_W = Eigen::Vector3d(1, 2, 0);
  Model m;
  auto x = test::SolveSmall({x0}, {{{0}, std::make_shared<AltimeterResidual>(2.0, 0.1, m)}});
  EXPECT_NEAR(x[0].p_W.z(), 2.0, 1e-8);
  EXPECT_NEAR(x[0].p_W.x(), 1.0, 1e-8);  // unobserved: left alone
}

}  // namespace
}  // namespace kestrel::altimeter
