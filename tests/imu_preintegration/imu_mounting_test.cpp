// The IMU's mounting rotation as a variable (imu_mounting.hpp; docs/math.md, "Variables beyond the states"):
// the factor's and the predictor's Jacobians against numeric differentiation, the
// residual at the truth of an IMU turned in its body, and the motion model's use of
// the variable's estimate.
#include "imu_preintegration/imu_mounting.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "imu_preintegration/imu_motion_model.hpp"
#include "motion_test_support.hpp"
#include "kestrel/so3.hpp"
#include "kestrel/testing/jacobian_check.hpp"
#include "kestrel/testing/scenario.hpp"

namespace kestrel::imu {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
using kestrel::testing::RandomState;
using kestrel::testing::SmoothScenario;
using kestrel::testing::TestVariable;

const Vector3d kGravity(0.0, 0.0, -9.81);
// An IMU turned by 2, -3 and 5 degrees in its body.
const Quaterniond kMounting(so3::FromRollPitchYaw(2 * M_PI / 180, -3 * M_PI / 180, 5 * M_PI / 180));

ImuNoise Noise() {
  ImuNoise n;
  n.gravity_W = kGravity;
  return n;
}

TestVariable Rotation(const Quaterniond& q) { return {VariableKind::kRotation, {q.x(), q.y(), q.z(), q.w()}}; }

/// The figure-of-eight's IMU over [t0, t0 + T) at 200 Hz as an IMU mounted at q_BS measures it.
std::vector<ImuSample> MountedSamples(double t0, double T, const Quaterniond& q_BS) {
  const SmoothScenario s = SmoothScenario::Figure8();
  const Eigen::Matrix3d R_SB = q_BS.toRotationMatrix().transpose();
  std::vector<ImuSample> out;
  for (int k = 0; k < static_cast<int>(std::lround(T * 200.0)); ++k) {
    const double t = t0 + k / 200.0;
    const Eigen::Matrix<double, 6, 1> m = s.Imu(t, kGravity);
    out.push_back({FromSeconds(t), R_SB * m.head<3>(), R_SB * m.tail<3>()});
  }
  return out;
}

std::shared_ptr<Preintegration> Integrate(const std::vector<ImuSample>& samples, const Vector3d& ba_bar = {0, 0, 0},
                                          const Vector3d& bg_bar = {0, 0, 0}) {
  auto pim = std::make_shared<Preintegration>(Noise(), ba_bar, bg_bar);
  for (const ImuSample& s : samples) pim->Integrate(s.a_m, s.w_m, 0.005);
  return pim;
}

double WhitenedNorm(const MountedImuFactor& f, const NavState& x_i, const NavState& x_j, const Quaterniond& q) {
  const NavState* states[] = {&x_i, &x_j};
  const double v[] = {q.x(), q.y(), q.z(), q.w()};
  const double* vars[] = {v};
  Eigen::Matrix<double, 9, 1> r;
  EXPECT_TRUE(f.Evaluate(states, vars, r.data(), nullptr, nullptr));
  return r.norm();
}

TEST(MountedImuFactor, JacobiansAtRandomStatesAndMountings) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const NavState x_i = RandomState(seed), x_j = RandomState(100 + seed);
    const Quaterniond q = so3::ExpQ(RandomState(200 + seed).p_W * 0.2);  // up to ~1 rad
    MountedImuFactor factor(Integrate(MountedSamples(2.0 + seed, 0.5, q), x_i.ba + Vector3d(0.02, 0, -0.01)), 0);
    const auto check = kestrel::testing::CheckJacobians(factor, {x_i, x_j}, {Rotation(q)});
    EXPECT_TRUE(check.ok) << "seed " << seed << "\n" << check.report;
    EXPECT_LT(check.max_relative_error, 1e-6);
  }
}

TEST(MountedImuFactor, FitsTheTruthOnlyWithTheTrueMounting) {
  const SmoothScenario s = SmoothScenario::Figure8();
  MountedImuFactor factor(Integrate(MountedSamples(4.0, 0.5, kMounting)), 0);
  const NavState x_i = s.State(4.0), x_j = s.State(4.5);
  EXPECT_LT(WhitenedNorm(factor, x_i, x_j, kMounting), 0.5);
  EXPECT_GT(WhitenedNorm(factor, x_i, x_j, Quaterniond::Identity()), 10.0);
  // The IMU's attitude carries the mounting; positions, velocities and biases are the body's.
  const NavState imu = ToImuFrame(x_i, kMounting);
  EXPECT_LT((imu.R_WB() - x_i.R_WB() * kMounting.toRotationMatrix()).norm(), 1e-12);
  EXPECT_EQ((imu.p_W - x_i.p_W).norm(), 0.0);
  EXPECT_LT(FromImuFrame(imu, kMounting).Minus(x_i).norm(), 1e-12);
}

TEST(MountedPredictor, PredictsTheBodyAndItsJacobian) {
  const SmoothScenario s = SmoothScenario::Figure8();
  const MountedPredictor truth(*Integrate(MountedSamples(4.0, 0.3, kMounting)), kMounting);
  NavState x_t;
  ASSERT_TRUE(truth.Predict(s.State(4.0), &x_t, nullptr));
  EXPECT_LT(x_t.Minus(s.State(4.3)).norm(), 5e-3);
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const Quaterniond q = so3::ExpQ(RandomState(300 + seed).p_W * 0.2);
    const MountedPredictor p(*Integrate(MountedSamples(1.0 + seed, 0.3, q), Vector3d(0.01, 0, 0)), q);
    const auto check = kestrel::testing::CheckPredictorJacobian(p, RandomState(seed));
    EXPECT_TRUE(check.ok) << "seed " << seed << "\n" << check.report;
  }
}

ImuMotionModel MountedModel() {
  ImuMotionOptions o;
  o.noise = Noise();
  o.body = "uav";
  o.topic = "/uav/imu";
  o.mounting = 0;
  ImuMotionModel model(o);
  for (const ImuSample& m : MountedSamples(0.0, 2.0, kMounting)) model.OnMeasurement(ImuMeasurement(m.stamp, m.a_m, m.w_m));
  return model;
}

TEST(ImuMotionModel, UsesTheMountingEstimate) {
  const SmoothScenario s = SmoothScenario::Figure8();
  ImuMotionModel model = MountedModel();
  FakeContext ctx;
  ctx.variables[0] = {kMounting.x(), kMounting.y(), kMounting.z(), kMounting.w()};
  const Time t_a = FromSeconds(0.3), t_b = FromSeconds(0.8);
  ctx.estimates[0] = s.State(0.3);
  ctx.estimates[1] = s.State(0.8);
  model.OnNewState({{0, 0}, t_a}, {{0, 1}, t_b}, ctx);
  ASSERT_EQ(ctx.added.size(), 2u);  // the mounted IMU factor and the bias random walk
  const auto* factor = dynamic_cast<const MountedImuFactor*>(ctx.added[0].residual.get());
  ASSERT_NE(factor, nullptr);
  EXPECT_EQ(factor->VariableIds(), std::vector<int>{0});
  EXPECT_LT(WhitenedNorm(*factor, s.State(0.3), s.State(0.8), kMounting), 1.0);
  // Predictions and the angular rate are the body's, with the variable's value.
  auto pred = model.Predictor(t_a, FromSeconds(0.55), s.State(0.3));
  ASSERT_NE(pred, nullptr);
  NavState x;
  ASSERT_TRUE(pred->Predict(s.State(0.3), &x, nullptr));
  EXPECT_LT(x.Minus(s.State(0.55)).norm(), 5e-3);
  const auto rate = model.AngularRate(FromSeconds(0.5), s.State(0.5));
  ASSERT_TRUE(rate);
  EXPECT_LT((*rate - s.BodyRate(0.5)).norm(), 1e-9);
  // A mounting that moves by 0.5 mrad is kept; by 2 mrad it is taken, and a solve asked for.
  const Quaterniond small = kMounting * so3::ExpQ(Vector3d(5e-4, 0, 0));
  ctx.variables[0] = {small.x(), small.y(), small.z(), small.w()};
  EXPECT_FALSE(model.Relinearize(ctx));
  EXPECT_LT(model.mounting_estimate().angularDistance(kMounting), 1e-12);
  const Quaterniond moved = kMounting * so3::ExpQ(Vector3d(0, 2e-3, 0));
  ctx.variables[0] = {moved.x(), moved.y(), moved.z(), moved.w()};
  EXPECT_TRUE(model.Relinearize(ctx));
  EXPECT_LT(model.mounting_estimate().angularDistance(moved), 1e-12);
}

}  // namespace
}  // namespace kestrel::imu
