// kestrel::testing::SmoothScenario: analytic derivatives against numeric ones.
#include "kestrel/testing/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "kestrel/so3.hpp"

namespace kestrel::testing {
namespace {

// Central differences with step h have truncation error ~h^2/6 * |f'''|; the
// fastest term below (0.3 m at 1.1 Hz) has a fourth derivative of position of
// ~700 m/s^4, so h = 1e-5 s gives ~1.2e-8 for the acceleration, and rounding
// adds ~1e-16 * |f| / h ~ 1e-10 (|f| ~ 10 after 30 s of drift). Tolerance 1e-7.
constexpr double kH = 1e-5;
constexpr double kTol = 1e-7;

SmoothScenario Busy() {
  // Large angles (pitch up to ~1.2 rad) and fast terms, to exercise every term of E.
  SmoothScenario::Axis x{1.0, 2.0, 0.3, 0.1, 0.5, 0.9, 0.2, 0.4};
  SmoothScenario::Axis y{-2.0, 1.5, 0.2, 0.7, 0.3, 1.1, 1.3, -0.2};
  SmoothScenario::Axis z{3.0, 0.8, 0.25, 0.0, 0.2, 0.7, 0.5, 0.1};
  SmoothScenario::Axis roll{0.2, 0.6, 0.3, 0.0, 0.2, 0.8, 1.0, 0.0};
  SmoothScenario::Axis pitch{0.1, 0.9, 0.2, 0.4, 0.2, 0.6, 0.3, 0.0};
  SmoothScenario::Axis yaw{-0.5, 1.5, 0.15, 0.2, 0.3, 0.5, 0.0, 0.3};
  return SmoothScenario(x, y, z, roll, pitch, yaw);
}

void CheckDerivatives(const SmoothScenario& s) {
  for (double t = 0.0; t < 30.0; t += 0.37) {
    // Body rate: Log(R(t-h)^T R(t+h)) / (2h) = w_B(t) + O(h^2).
    const Eigen::Vector3d w_num =
        so3::Log(Eigen::Matrix3d(s.Rotation(t - kH).transpose() * s.Rotation(t + kH))) / (2.0 * kH);
    EXPECT_LT((w_num - s.BodyRate(t)).norm(), kTol) << "t = " << t;
    const Eigen::Vector3d v_num = (s.Position(t + kH) - s.Position(t - kH)) / (2.0 * kH);
    EXPECT_LT((v_num - s.Velocity(t)).norm(), kTol) << "t = " << t;
    const Eigen::Vector3d a_num = (s.Velocity(t + kH) - s.Velocity(t - kH)) / (2.0 * kH);
    EXPECT_LT((a_num - s.Acceleration(t)).norm(), kTol) << "t = " << t;
  }
}

TEST(SmoothScenario, DerivativesOfFigure8) { CheckDerivatives(SmoothScenario::Figure8()); }

TEST(SmoothScenario, DerivativesWithLargeAngles) { CheckDerivatives(Busy()); }

TEST(SmoothScenario, RotationMatchesEulerAngles) {
  const SmoothScenario s = Busy();
  const double t = 1.7;
  const Eigen::Vector3d rpy = so3::RollPitchYaw(s.Rotation(t));
  EXPECT_NEAR(rpy(0),
              0.2 + 0.6 * std::sin(2 * M_PI * 0.3 * t) + 0.2 * std::sin(2 * M_PI * 0.8 * t + 1.0),
              1e-12);
  EXPECT_NEAR(
      rpy(1),
      0.1 + 0.9 * std::sin(2 * M_PI * 0.2 * t + 0.4) + 0.2 * std::sin(2 * M_PI * 0.6 * t + 0.3),
      1e-12);
}

TEST(SmoothScenario, LinearRateTerm) {
  SmoothScenario::Axis x;
  x.offset = 1.0;
  x.rate = 2.0;
  SmoothScenario s(x, {}, {}, {}, {}, {});
  EXPECT_NEAR(s.Position(3.0).x(), 7.0, 1e-12);
  EXPECT_NEAR(s.Velocity(3.0).x(), 2.0, 1e-12);
  EXPECT_NEAR(s.Acceleration(3.0).x(), 0.0, 1e-12);
}

TEST(SmoothScenario, StateAndImu) {
  const SmoothScenario s = SmoothScenario::Figure8();
  const Eigen::Vector3d g(0, 0, -9.81);
  const double t = 12.3;
  const NavState x = s.State(t);
  EXPECT_LT((x.R_WB() - s.Rotation(t)).norm(), 1e-12);
  EXPECT_LT((x.p_W - s.Position(t)).norm(), 1e-12);
  EXPECT_LT((x.v_W - s.Velocity(t)).norm(), 1e-12);
  EXPECT_EQ(x.ba, Eigen::Vector3d::Zero());
  EXPECT_EQ(x.bg, Eigen::Vector3d::Zero());
  const Eigen::Matrix<double, 6, 1> m = s.Imu(t, g);
  EXPECT_LT((s.Rotation(t) * m.head<3>() + g - s.Acceleration(t)).norm(), 1e-12);
  EXPECT_LT((m.tail<3>() - s.BodyRate(t)).norm(), 1e-12);
}

TEST(SmoothScenario, Figure8HasTheAdvertisedShape) {
  const SmoothScenario s = SmoothScenario::Figure8();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  double mean_speed = 0, max_speed = 0, max_tilt = 0, yaw_lo = 1e9, yaw_hi = -1e9;
  int n = 0;
  for (double t = 0; t < 100.0; t += 0.01) {
    const Eigen::Vector3d p = s.Position(t);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    const double speed = s.Velocity(t).norm();
    mean_speed += speed;
    ++n;
    max_speed = std::max(max_speed, speed);
    const Eigen::Vector3d rpy = so3::RollPitchYaw(s.Rotation(t));
    max_tilt = std::max({max_tilt, std::abs(rpy(0)), std::abs(rpy(1))});
    yaw_lo = std::min(yaw_lo, rpy(2));
    yaw_hi = std::max(yaw_hi, rpy(2));
  }
  const Eigen::Vector3d extent = hi - lo;
  EXPECT_GT(extent.x(), 18.0);
  EXPECT_LT(extent.x(), 22.0);
  EXPECT_GT(extent.y(), 8.0);
  EXPECT_GT(extent.z(), 0.8);
  EXPECT_LT(extent.z(), 1.6);
  EXPECT_GT(lo.z(), 1.0);
  EXPECT_LT(hi.z(), 3.0);
  // Speeds: ~1.5 m/s on average, up to ~3 m/s with the sideways weaving.
  mean_speed /= n;
  EXPECT_GT(mean_speed, 1.0);
  EXPECT_LT(mean_speed, 2.0);
  EXPECT_LT(max_speed, 3.5);
  EXPECT_GT(max_tilt, 0.1);
  EXPECT_LT(max_tilt, 0.21);
  EXPECT_GT(yaw_hi - yaw_lo, 1.5);
}

}  // namespace
}  // namespace kestrel::testing
