#include <gtest/gtest.h>

#include "kestrel/so3.hpp"
#include "kestrel/testing/jacobian_check.hpp"
#include "small_solve.hpp"
#include "uwb_range/range_residual.hpp"

namespace kestrel::uwb_range {
namespace {

TEST(RangeResidual, ValueWithAntennas) {
  NavState a, b;
  a.p_W = Eigen::Vector3d(0, 0, 2);
  b.p_W = Eigen::Vector3d(3, 0, 0);
  b.q_WB = Eigen::Quaterniond(so3::Exp(Eigen::Vector3d(0, 0, M_PI)));
  // Antenna of b 1 m ahead of it in its frame: rotated by 180 deg -> (2, 0, 0).
  RangeResidual r(std::sqrt(4.0 + 4.0), 0.1, Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0));
  const NavState* xs[] = {&a, &b};
  double res;
  ASSERT_TRUE(r.Evaluate(xs, &res, nullptr));
  EXPECT_NEAR(res, 0.0, 1e-12);
}

// Issue 11: a range bias as a variable: r = (|...| + b - z) / sigma.
TEST(VariableRangeResidual, AddsTheBiasAndItsJacobiansMatchNumeric) {
  NavState a;
  a.p_W = Eigen::Vector3d(3, 4, 0);
  VariableRangeResidual r(RangeResidual::ToAnchor(5.2, 0.1, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), {0});
  const NavState* xs[] = {&a};
  const double bias = 0.2;
  const double* vs[] = {&bias};
  double res = 1;
  ASSERT_TRUE(r.Evaluate(xs, vs, &res, nullptr, nullptr));
  EXPECT_NEAR(res, 0.0, 1e-12);  // 5 m true + 0.2 m bias = 5.2 m measured
  for (unsigned seed = 1; seed <= 4; ++seed) {
    VariableRangeResidual between(RangeResidual(4.0, 0.1, Eigen::Vector3d(0.1, -0.2, 0.05), Eigen::Vector3d(-0.3, 0.1, 0.4)), {3});
    auto c = testing::CheckJacobians(between, {testing::RandomState(seed), testing::RandomState(seed + 100)},
                                     {{VariableKind::kVector, {0.05 * seed}}});
    EXPECT_TRUE(c.ok) << c.report;
    // Given without its variable, the check says so instead of passing.
    auto missing = testing::CheckJacobians(between, {testing::RandomState(seed), testing::RandomState(seed + 100)});
    EXPECT_FALSE(missing.ok);
    EXPECT_NE(missing.report.find("takes 1 variables"), std::string::npos) << missing.report;
  }
}

// Issue 11: the antennas' lever arms as variables, alone and with a bias: the residual is the
// constant range's at the variables' values, and every Jacobian matches numeric differentiation.
TEST(VariableRangeResidual, AntennaLeverArmsAsVariables) {
  const Eigen::Vector3d l_a(0.1, -0.2, 0.05), l_b(-0.3, 0.1, 0.4);
  const testing::TestVariable bias{VariableKind::kVector, {0.07}}, va{VariableKind::kVector, {l_a.x(), l_a.y(), l_a.z()}},
      vb{VariableKind::kVector, {l_b.x(), l_b.y(), l_b.z()}};
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const NavState x_a = testing::RandomState(seed), x_b = testing::RandomState(seed + 100);
    const RangeResidual wrong(4.0, 0.1, Eigen::Vector3d(9, 9, 9), Eigen::Vector3d(-9, 9, 9));  // replaced by the variables
    const VariableRangeResidual both(wrong, {5, 1, 2});
    EXPECT_EQ(both.VariableIds(), (std::vector<int>{5, 1, 2}));
    auto c = testing::CheckJacobians(both, {x_a, x_b}, {bias, va, vb});
    EXPECT_TRUE(c.ok) << c.report;
    const NavState* xs[] = {&x_a, &x_b};
    const double* vs[] = {va.value.data(), vb.value.data()};
    double with_variables = 0, constant = 1;
    ASSERT_TRUE(VariableRangeResidual(wrong, {-1, 1, 2}).Evaluate(xs, vs, &with_variables, nullptr, nullptr));
    ASSERT_TRUE(RangeResidual(4.0, 0.1, l_a, l_b).Evaluate(xs, &constant, nullptr));
    EXPECT_NEAR(with_variables, constant, 1e-12);
    // To an anchor: the first body's antenna only.
    const VariableRangeResidual anchor(RangeResidual::ToAnchor(3.0, 0.1, Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 2, 3)),
                                       {-1, 0, -1});
    auto d = testing::CheckJacobians(anchor, {x_a}, {va});
    EXPECT_TRUE(d.ok) << d.report;
  }
}

TEST(RangeResidual, JacobiansMatchNumericBetweenBodiesAndToAnAnchor) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    RangeResidual between(4.0, 0.1, Eigen::Vector3d(0.1, -0.2, 0.05), Eigen::Vector3d(-0.3, 0.1, 0.4));
    auto c = testing::CheckJacobians(between, {testing::RandomState(seed), testing::RandomState(seed + 100)});
    EXPECT_TRUE(c.ok) << c.report;
    RangeResidual anchor = RangeResidual::ToAnchor(5.0, 0.2, Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(5, -4, 3));
    auto d = testing::CheckJacobians(anchor, {testing::RandomState(seed)});
    EXPECT_TRUE(d.ok) << d.report;
  }
}

TEST(RangeResidual, RangesToFourAnchorsAloneRecoverThePosition) {
  const Eigen::Vector3d truth(1.5, -2.0, 1.2);
  const Eigen::Vector3d anchors[] = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {5, 5, 4}};
  std::vector<test::SmallFactor> f;
  for (const auto& a : anchors)
    f.push_back({{0}, std::make_shared<RangeResidual>(RangeResidual::ToAnchor((truth - a).norm(), 0.1,
                                                                               Eigen::Vector3d::Zero(), a))});
  NavState x0;
  x0.p_W = Eigen::Vector3d(4, 1, 3);
  auto x = test::SolveSmall({x0}, f);
  EXPECT_LT((x[0].p_W - truth).norm(), 1e-6);
}

}  // namespace
}  // namespace kestrel::uwb_range
