// HoverScenario with hover_period (examples/uav_ugv/hover_scenario.hpp): the
// windows recur every period with their ramps and catch-ups; the first period is
// the motion without repetition bit for bit; the motion stays continuous
// (position, velocity, acceleration, no kink) where periods meet and where a copy
// begins or ends; later periods repeat the first one's geometry between the two
// vehicles; a period too short for the windows is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "hover_scenario.hpp"

namespace kestrel::sim {
namespace {

constexpr double kPeriod = 150.0;

/// The study's motion (configs/scenarios/uav_ugv.yaml) with the windows repeating.
HoverScenario::Config Study(double period, double catch_up = 15.0) {
  HoverScenario::Config c;
  c.duration = 3 * kPeriod;
  c.ugv_start = 6.0;
  c.ugv_start_ramp = 3.0;
  c.follow_lag = 2.0;
  c.catch_up = catch_up;
  c.takeoff_start = 1.0;
  c.takeoff_duration = 4.0;
  c.ground_height = 0.3;
  c.hover_period = period;
  return c;
}

TEST(HoverScenarioRepetition, FirstPeriodIsExactlyTheMotionWithoutRepetition) {
  const HoverScenario once(Study(0.0)), repeated(Study(kPeriod));
  const double r = once.config().ramp;
  const double first_copy = once.HoverWindows().front().start - r + kPeriod;  // 170.5 s
  for (double t = 0.0; t < first_copy; t += 0.01) {
    ASSERT_EQ(repeated.UavPosition(t), once.UavPosition(t)) << t;
    ASSERT_EQ(repeated.UavVelocity(t), once.UavVelocity(t)) << t;
    ASSERT_EQ(repeated.UavAcceleration(t), once.UavAcceleration(t)) << t;
    ASSERT_EQ(repeated.InHover(t), once.InHover(t)) << t;
  }
  // Then the first copy's ramp slows the UAV down, where without repetition it follows on.
  const double mid = once.HoverWindows().front().start + kPeriod + 1.0;
  EXPECT_EQ(repeated.TimeWarp(mid, 1), 0.0);
  EXPECT_EQ(once.TimeWarp(mid, 1), 1.0);
}

TEST(HoverScenarioRepetition, WindowsRecurEveryPeriod) {
  const HoverScenario s(Study(kPeriod));
  const auto& w = s.HoverWindows();
  const std::vector<HoverScenario::Window> all = s.HoverWindowsUntil(3 * kPeriod);
  ASSERT_EQ(all.size(), 3 * w.size());
  for (std::size_t n = 0; n < 3; ++n)
    for (std::size_t k = 0; k < w.size(); ++k) {
      EXPECT_EQ(all[n * w.size() + k].start, w[k].start + n * kPeriod);
      EXPECT_EQ(all[n * w.size() + k].end, w[k].end + n * kPeriod);
    }
  EXPECT_EQ(s.HoverWindowsUntil(w[2].start + kPeriod).size(), w.size() + 3);  // the third copy starts exactly then
  for (double t = 0.005; t < kPeriod; t += 0.01)
    for (int n = 1; n <= 3; ++n) ASSERT_EQ(s.InHover(t + n * kPeriod), s.InHover(t)) << t << " + " << n << " P";
  for (const auto& c : all) EXPECT_EQ(s.TimeWarp(0.5 * (c.start + c.end), 1), 0.0) << c.start;  // holds position
}

/// Where something changes in the repetition: the start of period n, the first
/// copy-n ramp (where TimeWarp switches to copy n), the end of copy n-1's last
/// catch-up, and the edges of copy n's plateaus.
std::vector<double> Joints(const HoverScenario& s, int n) {
  const auto& c = s.config();
  const auto& w = c.hover;
  std::vector<double> t = {n * kPeriod, w.front().start - c.ramp + n * kPeriod,
                           w.back().end + c.ramp + c.catch_up + (n - 1) * kPeriod};
  for (const auto& x : w) {
    t.push_back(x.start + n * kPeriod);
    t.push_back(x.end + c.ramp + n * kPeriod);
  }
  return t;
}

TEST(HoverScenarioRepetition, MotionIsContinuousWherePeriodsMeet) {
  // Across a joint, 2 eps = 2e-7 s of motion moves the UAV by < 4e-7 m (speed < 2 m/s) and
  // changes its velocity by < 1e-6 m/s (|a| < 5 m/s^2) and its acceleration by < 1e-5 m/s^2
  // (the smoothstep ramps' jerk < 50 m/s^3); a jump in s of one hover's delay would move it
  // by metres. Central differences over h = 1e-4 across the joint match the analytic
  // velocity to ~1e-7 (hover_scenario_test.cpp), and the acceleration to ~h |jerk jump| / 4
  // ~ 3e-6 (the smoothstep's third derivative jumps at a ramp's ends; the motion is C2,
  // not C3): a kink (a jump of s' or s'') would be off by half the jump.
  constexpr double eps = 1e-7, h = 1e-4;
  for (double catch_up : {15.0, 0.0}) {
    const HoverScenario s(Study(kPeriod, catch_up));
    for (int n : {1, 2, 3, 40}) {
      for (double t : Joints(s, n)) {
        const auto at = [&](double dt) { return t + dt; };
        EXPECT_LT(std::abs(s.TimeWarp(at(eps)) - s.TimeWarp(at(-eps))), 1e-6) << t << " catch-up " << catch_up;
        EXPECT_LT((s.UavPosition(at(eps)) - s.UavPosition(at(-eps))).norm(), 1e-6) << t << " catch-up " << catch_up;
        EXPECT_LT((s.UavVelocity(at(eps)) - s.UavVelocity(at(-eps))).norm(), 1e-5) << t << " catch-up " << catch_up;
        EXPECT_LT((s.UavAcceleration(at(eps)) - s.UavAcceleration(at(-eps))).norm(), 1e-4)
            << t << " catch-up " << catch_up;
        const Eigen::Vector3d v_num = (s.UavPosition(at(h)) - s.UavPosition(at(-h))) / (2 * h);
        EXPECT_LT((v_num - s.UavVelocity(t)).norm(), 1e-6) << t << " catch-up " << catch_up;
        const Eigen::Vector3d a_num = (s.UavVelocity(at(h)) - s.UavVelocity(at(-h))) / (2 * h);
        EXPECT_LT((a_num - s.UavAcceleration(t)).norm(), 1e-5) << t << " catch-up " << catch_up;
      }
    }
  }
}

TEST(HoverScenarioRepetition, LaterPeriodsRepeatTheFirstPeriodsGeometry) {
  const HoverScenario s(Study(kPeriod));
  const double lag = s.config().follow_lag;
  // After the UGV is up to speed (9 s), the UAV's place on the path relative to the
  // UGV's is the same in every period, and so (up to the UAV's position-hold jitter,
  // a few cm, not periodic) are the distance and height between the two vehicles,
  // which decide the LiDAR's view: 150 s is 2.5 eights, so odd periods fly the mirror
  // image x -> -x of the first, at the same distances.
  for (double t = 10.0; t < kPeriod; t += 0.05) {
    const double behind = s.TimeWarp(t) - s.UgvWarp(t - lag);
    const Eigen::Vector3d d0 = s.UavPosition(t) - s.UgvPosition(t);
    for (int n = 1; n <= 3; ++n) {
      const double tn = t + n * kPeriod;
      ASSERT_NEAR(s.TimeWarp(tn) - s.UgvWarp(tn - lag), behind, 1e-9) << t << " + " << n << " P";
      const Eigen::Vector3d dn = s.UavPosition(tn) - s.UgvPosition(tn);
      ASSERT_NEAR(dn.head<2>().norm(), d0.head<2>().norm(), 0.08) << t << " + " << n << " P";
      ASSERT_NEAR(dn.z(), d0.z(), 0.03) << t << " + " << n << " P";
    }
  }
  // Without catch-up the delays add up: each period puts the UAV its windows' delays
  // further behind (measured at the end of a period, after its last window).
  const HoverScenario slow(Study(kPeriod, 0.0));
  double delays = 0.0;
  for (const auto& w : slow.HoverWindows()) delays += (w.end - w.start) + slow.config().ramp;
  for (int n = 1; n <= 3; ++n) {
    const double t = n * kPeriod;
    EXPECT_NEAR(slow.TimeWarp(t) - slow.UgvWarp(t - lag), -n * delays, 1e-9) << n;
  }
}

TEST(HoverScenarioRepetition, RefusesAPeriodShorterThanTheWindows) {
  // Default windows [22, 29] ... [128, 135], ramp 1.5 s, catch-up 15 s: from the first
  // rising ramp (20.5 s) to the last catch-up's end (151.5 s) they take 131 s.
  EXPECT_NO_THROW(HoverScenario{Study(131.0)});
  EXPECT_THROW(HoverScenario{Study(130.9)}, std::invalid_argument);
  EXPECT_NO_THROW(HoverScenario{Study(116.0, 0.0)});  // without catch-up: 20.5 .. 136.5 s, 116 s
  EXPECT_THROW(HoverScenario{Study(115.9, 0.0)}, std::invalid_argument);
  EXPECT_THROW(HoverScenario{Study(-1.0)}, std::invalid_argument);
  HoverScenario::Config none = Study(10.0);
  none.hover = {};
  EXPECT_NO_THROW(HoverScenario{none});  // nothing to repeat
  EXPECT_TRUE(HoverScenario(none).HoverWindowsUntil(1000.0).empty());
}

}  // namespace
}  // namespace kestrel::sim
