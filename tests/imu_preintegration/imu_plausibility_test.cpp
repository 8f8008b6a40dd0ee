// The IMU's set-up doubts: data logged in g or deg/s, read as SI, gives a
// wrong solution without any error; these say so.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "imu_preintegration/imu_plausibility.hpp"

namespace kestrel::imu {
namespace {

constexpr double kG = 9.81;

/// 2 s at 100 Hz: specific force `a` and rate `w` plus noise, rotating about z at `spin` rad/s.
ImuPlausibility Feed(Eigen::Vector3d a, Eigen::Vector3d w, double noise_a = 0.01, double noise_w = 0.001) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  ImuPlausibility p(FromSeconds(2.0), kG);
  for (int k = 0; k <= 201; ++k)  // the last one past the span
    p.Add(FromSeconds(0.01 * k), a + noise_a * Eigen::Vector3d(n(rng), n(rng), n(rng)),
          w + noise_w * Eigen::Vector3d(n(rng), n(rng), n(rng)));
  EXPECT_TRUE(p.Ready());
  return p;
}

bool Says(const ImuPlausibility& p, const std::string& what) {
  for (const auto& f : p.Findings())
    if (f.find(what) != std::string::npos) return true;
  return false;
}

TEST(ImuPlausibility, SiDataStillOrMovingRaisesNoDoubt) {
  EXPECT_TRUE(Feed({0, 0, kG}, {0.001, -0.002, 0.0005}).Findings().empty());  // still, small biases
  EXPECT_TRUE(Feed({1.0, -2.0, kG}, {0.3, -0.5, 1.2}, 2.0, 0.3).Findings().empty());  // a flight
  // The figure-eight example's start: a steady yaw turn of 0.234 rad/s with |a| steady near g
  // (which a still IMU with a 13 deg/s bias read as rad/s would also give: not flagged).
  EXPECT_TRUE(Feed({-2.49, -0.42, 9.38}, {0.114, -0.018, 0.235}, 0.2, 0.01).Findings().empty());
}

TEST(ImuPlausibility, SpecificForceInG) {
  const auto p = Feed({0, 0, 1.0}, {0, 0, 0}, 0.001);
  EXPECT_TRUE(Says(p, "about 1 where g is 9.81 m/s^2: is the accelerometer logged in g?")) << p.Findings().at(0);
  EXPECT_TRUE(Says(Feed({0, 0, 981.0}, {0, 0, 0}), "far from g = 9.81"));  // cm/s^2
}

TEST(ImuPlausibility, RatesInDegreesPerSecond) {
  // A turn at 40 deg/s, read as 40 rad/s: past 2000 deg/s.
  EXPECT_TRUE(Says(Feed({0, 0, kG}, {0, 0, 40.0}, 1.0, 1.0), "beyond any MEMS gyro's range"));
  // The quadrotor's straight flight (../shared/data, path 2): 5.8 deg/s on average, vibrating.
  EXPECT_TRUE(Says(Feed({0, 0, kG}, {3.0, 4.0, 3.0}, 3.0, 2.0), "mean angular rate"));
}

TEST(ImuPlausibility, NotReadyBeforeItsSpan) {
  ImuPlausibility p(FromSeconds(2.0), kG);
  p.Add(0, {0, 0, 1}, {0, 0, 0});
  p.Add(FromSeconds(2.0), {0, 0, 1}, {0, 0, 0});
  EXPECT_FALSE(p.Ready());  // covers it only once a later sample shows nothing is missing
  p.Add(FromSeconds(2.01), {0, 0, 1}, {0, 0, 0});
  EXPECT_TRUE(p.Ready());
}

}  // namespace
}  // namespace kestrel::imu
