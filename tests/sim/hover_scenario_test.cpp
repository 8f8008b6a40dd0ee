// kestrel::sim::HoverScenario (examples/uav_ugv, the study's motion): analytic
// truth against numeric derivatives, the time warp's shape, hover behaviour, and
// the IMU it implies.
#include "hover_scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "kestrel/so3.hpp"

namespace kestrel::sim {
namespace {

// Central differences with step h: truncation ~h^2/6 |f'''|. The fastest terms
// (attitude 0.41 Hz, jitter 0.67 Hz, smoothstep ramps of 1.5 s whose third
// derivative of s is 60/r^3 ~ 18 s^-3 times |g'| < 1 m/s) keep |f'''| below
// ~100, so h = 1e-4 gives < 2e-7; rounding adds ~1e-16 * |f| / h ~ 1e-11.
constexpr double kH = 1e-4;
constexpr double kTol = 1e-6;
const Eigen::Vector3d kG(0, 0, -9.81);

/// Times covering every piece of the time warp: a regular grid plus points
/// just around each ramp's edges (the repeated windows' too).
std::vector<double> SampleTimes(const HoverScenario& s) {
  std::vector<double> ts;
  for (double t = 0.0; t <= s.Duration(); t += 0.173) ts.push_back(t);
  const double r = s.config().ramp;
  const auto& c = s.config();
  std::vector<double> edges;
  for (const auto& w : s.HoverWindowsUntil(s.Duration()))
    for (double edge : {w.start - r, w.start, w.end, w.end + r, w.end + r + c.catch_up})
      edges.push_back(edge);
  for (double edge : {c.ugv_start, c.ugv_start + c.ugv_start_ramp, c.ugv_start + c.follow_lag,
                      c.takeoff_start, c.takeoff_start + c.takeoff_duration})
    edges.push_back(edge);
  for (double edge : edges)
    for (double d : {-3e-3, -1e-3, 1e-3, 3e-3, 0.3 * r, -0.3 * r}) ts.push_back(edge + d);
  return ts;
}

void CheckDerivatives(const HoverScenario& s) {
  for (double t : SampleTimes(s)) {
    const Eigen::Vector3d v_num = (s.UavPosition(t + kH) - s.UavPosition(t - kH)) / (2 * kH);
    EXPECT_LT((v_num - s.UavVelocity(t)).norm(), kTol) << "t = " << t;
    const Eigen::Vector3d a_num = (s.UavVelocity(t + kH) - s.UavVelocity(t - kH)) / (2 * kH);
    EXPECT_LT((a_num - s.UavAcceleration(t)).norm(), kTol) << "t = " << t;
    const Eigen::Vector3d w_num =
        so3::Log(Eigen::Matrix3d(s.UavRotation(t - kH).transpose() * s.UavRotation(t + kH))) /
        (2 * kH);
    EXPECT_LT((w_num - s.UavBodyRate(t)).norm(), kTol) << "t = " << t;
    const double ds_num = (s.TimeWarp(t + kH) - s.TimeWarp(t - kH)) / (2 * kH);
    EXPECT_NEAR(ds_num, s.TimeWarp(t, 1), kTol) << "t = " << t;
    const double dds_num = (s.TimeWarp(t + kH, 1) - s.TimeWarp(t - kH, 1)) / (2 * kH);
    EXPECT_NEAR(dds_num, s.TimeWarp(t, 2), kTol) << "t = " << t;
    // UGV.
    const Eigen::Vector3d u_num = (s.UgvPosition(t + kH) - s.UgvPosition(t - kH)) / (2 * kH);
    EXPECT_LT((u_num - s.UgvVelocity(t)).norm(), kTol) << "t = " << t;
    const Eigen::Vector3d ua_num = (s.UgvVelocity(t + kH) - s.UgvVelocity(t - kH)) / (2 * kH);
    EXPECT_LT((ua_num - s.UgvAcceleration(t)).norm(), kTol) << "t = " << t;
    const double yaw_num = so3::WrapAngle(s.UgvYaw(t + kH) - s.UgvYaw(t - kH)) / (2 * kH);
    EXPECT_NEAR(yaw_num, s.UgvYawRate(t), kTol) << "t = " << t;
  }
}

TEST(HoverScenario, DerivativesOfTheDefault) { CheckDerivatives(HoverScenario()); }

TEST(HoverScenario, DerivativesWithShortRampsAndAWindowAtTheStart) {
  HoverScenario::Config c;
  c.ramp = 0.8;
  c.hover = {{0.5, 3.0}, {10.0, 11.0}, {20.0, 30.0}};  // the first ramp begins before t = 0
  c.duration = 40.0;
  const HoverScenario s(c);
  CheckDerivatives(s);
  EXPECT_EQ(s.TimeWarp(0.0), 0.0);
}

/// Every optional phase on: the UGV starts at 6 s, the UAV takes off from its
/// deck at 1 s, trails it by 2 s and catches up within 15 s after each hover.
HoverScenario::Config FullConfig() {
  HoverScenario::Config c;
  c.ugv_start = 6.0;
  c.ugv_start_ramp = 3.0;
  c.follow_lag = 2.0;
  c.catch_up = 15.0;
  c.takeoff_start = 1.0;
  c.takeoff_duration = 4.0;
  c.ground_height = 0.3;
  return c;
}

TEST(HoverScenario, DerivativesWithStartLagCatchUpAndTakeoff) { CheckDerivatives(HoverScenario(FullConfig())); }

TEST(HoverScenario, DerivativesOverThreeRepeatedPeriods) {
  // The windows recurring every 150 s (hover_scenario_repetition_test.cpp), with and
  // without catch-up: the copies' ramps and catch-ups are as smooth as the windows'.
  for (double catch_up : {15.0, 0.0}) {
    HoverScenario::Config c = FullConfig();
    c.catch_up = catch_up;
    c.hover_period = 150.0;
    c.duration = 450.0;
    CheckDerivatives(HoverScenario(c));
  }
}

TEST(HoverScenario, TakesOffFromTheStandingUgvAndCatchesUpAfterEachHover) {
  const HoverScenario s(FullConfig());
  const auto& c = s.config();
  // Before anything moves: both vehicles still, the UAV on the UGV's deck, its IMU
  // reading exactly -g rotated into the body and no rotation.
  for (double t : {0.0, 0.5, 0.999}) {
    EXPECT_EQ(s.UgvVelocity(t).norm(), 0.0) << t;
    EXPECT_EQ(s.UavVelocity(t).norm(), 0.0) << t;
    EXPECT_NEAR((s.UavPosition(t) - s.UgvPosition(t) - Eigen::Vector3d(0, 0, 0.3)).norm(), 0.0, 1e-12);
    const Eigen::Matrix<double, 6, 1> m = s.UavImu(t, kG);
    EXPECT_LT((m.head<3>() - s.UavRotation(t).transpose() * -kG).norm(), 1e-12) << t;
    EXPECT_EQ(m.tail<3>().norm(), 0.0) << t;
  }
  // Airborne at the commanded height after take-off (jitter only a few cm).
  EXPECT_NEAR(s.Height(5.0), c.altitude, 1e-12);
  EXPECT_NEAR(s.UavPosition(5.5).z(), c.altitude, 0.05);
  // Following: the UAV is follow_lag behind on the path, also after each catch-up.
  const double cruise = c.ugv_start + c.ugv_start_ramp + c.follow_lag + 1.0;
  EXPECT_NEAR(s.TimeWarp(cruise), s.UgvWarp(cruise - c.follow_lag), 1e-9);
  for (const auto& w : s.HoverWindows()) {
    const double after = w.end + c.ramp + c.catch_up + 0.5;
    EXPECT_NEAR(s.TimeWarp(after), s.UgvWarp(after - c.follow_lag), 1e-9) << w.start;
    EXPECT_EQ(s.TimeWarp(0.5 * (w.start + w.end), 1), 0.0);  // holds position in hover
    // Catching up: faster than the UGV, at most 1 + 1.875 d / T.
    const double d = (w.end - w.start) + c.ramp;
    const double mid = w.end + c.ramp + 0.5 * c.catch_up;
    EXPECT_NEAR(s.TimeWarp(mid, 1), 1.0 + 1.875 * d / c.catch_up, 1e-12);
  }
}

TEST(HoverScenario, TimeWarpIsMonotoneWithPlateaus) {
  const HoverScenario s;
  const double r = s.config().ramp;
  ASSERT_EQ(s.HoverWindows().size(), 4u);
  EXPECT_EQ(s.TimeWarp(0.0), 0.0);
  double prev = s.TimeWarp(0.0);
  for (int i = 1; i <= 150000; ++i) {
    const double t = 1e-3 * i;
    const double sv = s.TimeWarp(t), ds = s.TimeWarp(t, 1);
    EXPECT_GE(sv, prev) << "t = " << t;
    prev = sv;
    EXPECT_GE(ds, 0.0) << "t = " << t;
    EXPECT_LE(ds, 1.0) << "t = " << t;
    // Strictly inside a ramp (1e-6 from its ends, where the smoothstep rounds to 0 or 1).
    bool on_ramp = false, near_window = false;
    for (const auto& w : s.HoverWindows()) {
      near_window |= t > w.start - r && t < w.end + r;
      on_ramp |= (t > w.start - r + 1e-6 && t < w.start - 1e-6) ||
                 (t > w.end + 1e-6 && t < w.end + r - 1e-6);
    }
    if (s.InHover(t)) {
      EXPECT_EQ(ds, 0.0) << "t = " << t;  // exactly: the bump is exactly 1 there
      EXPECT_EQ(s.TimeWarp(t, 2), 0.0) << "t = " << t;
    } else if (!near_window) {
      EXPECT_EQ(ds, 1.0) << "t = " << t;
      EXPECT_EQ(s.TimeWarp(t, 2), 0.0) << "t = " << t;
    } else if (on_ramp) {
      EXPECT_GT(ds, 0.0) << "t = " << t;
      EXPECT_LT(ds, 1.0) << "t = " << t;
    }
  }
  // Each window delays the UAV on the path by its length plus one ramp.
  double lag = 0.0;
  for (const auto& w : s.HoverWindows()) {
    lag += (w.end - w.start) + r;
    EXPECT_NEAR(s.TimeWarp(w.end + r + 0.5), w.end + r + 0.5 - lag, 1e-9);
  }
  // InHover is exactly the plateau.
  for (const auto& w : s.HoverWindows()) {
    EXPECT_TRUE(s.InHover(w.start));
    EXPECT_TRUE(s.InHover(w.end));
    EXPECT_TRUE(s.InHover(0.5 * (w.start + w.end)));
    EXPECT_FALSE(s.InHover(w.start - 1e-6));
    EXPECT_FALSE(s.InHover(w.end + 1e-6));
  }
}

TEST(HoverScenario, UavHoldsPositionWithSmallButNonZeroSpeed) {
  const HoverScenario s;
  for (const auto& w : s.HoverWindows()) {
    double sum2 = 0.0, max_speed = 0.0, min_speed = 1e9;
    int n = 0;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
    for (double t = w.start; t <= w.end; t += 0.01) {
      const double speed = s.UavVelocity(t).norm();
      sum2 += speed * speed;
      ++n;
      max_speed = std::max(max_speed, speed);
      min_speed = std::min(min_speed, speed);
      lo = lo.cwiseMin(s.UavPosition(t));
      hi = hi.cwiseMax(s.UavPosition(t));
    }
    const double rms = std::sqrt(sum2 / n);
    EXPECT_GT(rms, 0.015) << "window " << w.start;
    EXPECT_LT(rms, 0.07) << "window " << w.start;
    EXPECT_LT(max_speed, 0.12) << "window " << w.start;
    EXPECT_LT((hi - lo).maxCoeff(), 0.1) << "window " << w.start;  // a few cm of jitter
    // Meanwhile the UGV keeps driving.
    EXPECT_GT(s.UgvVelocity(0.5 * (w.start + w.end)).norm(), 0.4);
  }
  // Without jitter the hover is exactly still.
  HoverScenario::Config c;
  c.jitter_scale = 0.0;
  const HoverScenario still(c);
  const auto& w = still.HoverWindows()[1];
  EXPECT_EQ(still.UavVelocity(0.5 * (w.start + w.end)).norm(), 0.0);
  EXPECT_EQ(still.UavAcceleration(0.5 * (w.start + w.end)).norm(), 0.0);
}

TEST(HoverScenario, HasTheAdvertisedShape) {
  const HoverScenario s;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  double ugv_min = 1e9, ugv_max = 0, ugv_mean = 0, uav_max = 0, max_tilt = 0, max_sep = 0;
  double yaw_lo = 1e9, yaw_hi = -1e9;
  int n = 0;
  for (double t = 0; t <= s.Duration(); t += 0.01) {
    const Eigen::Vector3d u = s.UgvPosition(t);
    lo = lo.cwiseMin(u);
    hi = hi.cwiseMax(u);
    const double speed = s.UgvVelocity(t).norm();
    ugv_min = std::min(ugv_min, speed);
    ugv_max = std::max(ugv_max, speed);
    ugv_mean += speed;
    ++n;
    uav_max = std::max(uav_max, s.UavVelocity(t).norm());
    const Eigen::Vector3d rpy = so3::RollPitchYaw(s.UavRotation(t));
    max_tilt = std::max({max_tilt, std::abs(rpy(0)), std::abs(rpy(1))});
    yaw_lo = std::min(yaw_lo, rpy(2));
    yaw_hi = std::max(yaw_hi, rpy(2));
    max_sep = std::max(max_sep, (s.UavPosition(t) - u).norm());
    EXPECT_NEAR(s.UavPosition(t).z(), 2.0, 0.02);
    // The UAV is on the UGV's path, 2 m up, up to the jitter.
    EXPECT_LT((s.UavPosition(t) - s.Path(s.TimeWarp(t)) - Eigen::Vector3d(0, 0, 2)).norm(), 0.03);
  }
  ugv_mean /= n;
  EXPECT_NEAR(hi.x() - lo.x(), 12.0, 0.01);
  EXPECT_NEAR(hi.y() - lo.y(), 6.0, 0.01);
  EXPECT_EQ(hi.z(), 0.0);
  EXPECT_EQ(lo.z(), 0.0);
  EXPECT_GT(ugv_min, 0.4);
  EXPECT_LT(ugv_max, 0.9);
  EXPECT_GT(ugv_mean, 0.55);
  EXPECT_LT(uav_max, 1.0);
  EXPECT_GT(max_tilt, 0.05);
  EXPECT_LT(max_tilt, 0.1);
  EXPECT_GT(yaw_hi - yaw_lo, 1.0);
  EXPECT_GT(max_sep, 4.0);  // the UAV falls behind after the hovers
  // Before the first ramp the UAV is right above the UGV.
  EXPECT_LT((s.UavPosition(10.0) - s.UgvPosition(10.0) - Eigen::Vector3d(0, 0, 2)).norm(), 0.03);
  // UGV attitude: yaw along the velocity, level.
  const Eigen::Matrix3d Ru = s.UgvRotation(33.0);
  EXPECT_LT((Ru.col(0) - s.UgvVelocity(33.0).normalized()).norm(), 1e-12);
  EXPECT_NEAR(Ru(2, 2), 1.0, 1e-12);
}

TEST(HoverScenario, StateAndImu) {
  const HoverScenario s;
  for (double t : {12.3, 25.0, 60.7}) {
    const NavState x = s.UavState(t);
    EXPECT_LT((x.R_WB() - s.UavRotation(t)).norm(), 1e-12);
    EXPECT_LT((x.p_W - s.UavPosition(t)).norm(), 1e-12);
    EXPECT_LT((x.v_W - s.UavVelocity(t)).norm(), 1e-12);
    EXPECT_EQ(x.ba, Eigen::Vector3d::Zero());
    EXPECT_EQ(x.bg, Eigen::Vector3d::Zero());
    const Eigen::Matrix<double, 6, 1> m = s.UavImu(t, kG);
    EXPECT_LT((s.UavRotation(t) * m.head<3>() + kG - s.UavAcceleration(t)).norm(), 1e-12);
    EXPECT_LT((m.tail<3>() - s.UavBodyRate(t)).norm(), 1e-12);
  }
}

// The noise-free IMU, sampled as the simulator does (sample k holds the value at
// the middle of [t_k, t_k + dt)), integrated with plain Euler / zero-order hold
// (v += (R a + g) dt, p += v dt + a dt^2/2, R = R Exp(w dt), with R at the start
// of the sample, as the preintegration does) reproduces the truth over 5 s, also
// through hover windows and their ramps. That scheme's own error is the attitude
// lagging half a sample: ~dt/2 * |a_m| * (attitude change over 5 s, ~0.1 rad)
// ~ 2.5 mm/s (measured 0.5-3.5 mm/s). With the attitude at the sample's middle,
// R Exp(w dt/2), the remaining error is O(dt^2): ~1e-5 m/s (this checks that the
// samples are exact, not just close).
struct EulerResult {
  double dv, dp, dR;
};

EulerResult IntegrateImu(const HoverScenario& s, double t_start, bool midpoint_attitude) {
  const double dt = 1.0 / 200.0;
  const int n = 1000;  // 5 s
  Eigen::Matrix3d R = s.UavRotation(t_start);
  Eigen::Vector3d v = s.UavVelocity(t_start), p = s.UavPosition(t_start);
  for (int k = 0; k < n; ++k) {
    const Eigen::Matrix<double, 6, 1> m = s.UavImu(t_start + (k + 0.5) * dt, kG);
    const Eigen::Vector3d dphi = m.tail<3>() * dt;
    const Eigen::Matrix3d R_a = midpoint_attitude ? Eigen::Matrix3d(R * so3::Exp(0.5 * dphi)) : R;
    const Eigen::Vector3d a_W = R_a * m.head<3>() + kG;
    p += v * dt + 0.5 * a_W * dt * dt;
    v += a_W * dt;
    R = R * so3::Exp(dphi);
  }
  const double t_end = t_start + n * dt;
  return {(v - s.UavVelocity(t_end)).norm(), (p - s.UavPosition(t_end)).norm(),
          so3::Log(Eigen::Matrix3d(R.transpose() * s.UavRotation(t_end))).norm()};
}

TEST(HoverScenario, EulerIntegratedImuReproducesTruthThroughTakeoffAndCatchUp) {
  const HoverScenario s(FullConfig());
  // Take-off and UGV start, a hover's end and the catch-up, cruise.
  for (double t_start : {0.0, 4.0, 27.0, 33.0, 40.0}) {
    const EulerResult mid = IntegrateImu(s, t_start, true);
    EXPECT_LT(mid.dv, 5e-5) << "from " << t_start;
    EXPECT_LT(mid.dp, 1e-4) << "from " << t_start;
    EXPECT_LT(mid.dR, 1e-5) << "from " << t_start;
  }
}

TEST(HoverScenario, EulerIntegratedImuReproducesTruth) {
  const HoverScenario s;
  // From cruise, into the first hover, across the second, from the last one's ramp.
  for (double t_start : {5.0, 20.0, 55.5, 80.0, 126.0}) {
    const EulerResult zoh = IntegrateImu(s, t_start, false);
    EXPECT_LT(zoh.dv, 5e-3) << "from " << t_start;
    EXPECT_LT(zoh.dp, 2e-2) << "from " << t_start;
    EXPECT_LT(zoh.dR, 1e-5) << "from " << t_start;
    const EulerResult mid = IntegrateImu(s, t_start, true);
    EXPECT_LT(mid.dv, 5e-5) << "from " << t_start;
    EXPECT_LT(mid.dp, 1e-4) << "from " << t_start;
  }
}

TEST(HoverScenario, RejectsOverlappingWindows) {
  HoverScenario::Config c;
  c.hover = {{10.0, 15.0}, {16.0, 20.0}};  // ramps of 1.5 s overlap
  EXPECT_THROW(HoverScenario{c}, std::invalid_argument);
  c.hover = {{10.0, 15.0}, {18.0, 20.0}};  // exactly touching ramps are fine
  EXPECT_NO_THROW(HoverScenario{c});
  c.hover = {{20.0, 25.0}, {10.0, 15.0}};  // not sorted
  EXPECT_THROW(HoverScenario{c}, std::invalid_argument);
  c.hover = {{10.0, 10.0}};
  EXPECT_THROW(HoverScenario{c}, std::invalid_argument);
  c.hover = {{10.0, 15.0}, {30.0, 35.0}};
  c.catch_up = 13.0;  // 15 + 1.5 + 13 > 30 - 1.5
  EXPECT_THROW(HoverScenario{c}, std::invalid_argument);
  c.catch_up = 10.0;
  EXPECT_NO_THROW(HoverScenario{c});
  c.ugv_start = 5.0;
  c.ugv_start_ramp = 3.0;
  c.follow_lag = 1.0;  // 10 - 1.5 - 1 < 5 + 3
  EXPECT_THROW(HoverScenario{c}, std::invalid_argument);
  c.ugv_start = 4.0;
  EXPECT_NO_THROW(HoverScenario{c});
  c.catch_up = -1.0;
  EXPECT_THROW(HoverScenario{c}, std::invalid_argument);
  c.catch_up = 0.0;
  c.hover = {};
  c.ramp = 0.0;
  EXPECT_THROW(HoverScenario{c}, std::invalid_argument);
}

}  // namespace
}  // namespace kestrel::sim
