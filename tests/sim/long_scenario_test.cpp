// A run longer than pattern_period repeats the flight (docs/simulator.md section
// 2.5): three periods (450 s) against one (150 s), same seed, have three times the
// hover windows, about three times the hover reports and the LiDAR detections, the
// same LiDAR visibility in every period, and begin with the one-period run; LiDAR
// `windows` recur too; pattern_period 0 keeps the windows once; a period too short
// for the hover windows is refused naming the key.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "kestrel/error.hpp"
#include "kestrel/params_file.hpp"
#include "scenario_spec.hpp"
#include "sensor_models.hpp"

namespace kestrel::sim {
namespace {

constexpr double kPeriod = 150.0;

ScenarioSpec Spec(std::vector<std::string> sets = {}) {
  return ToSpec(LoadParamsFile("", ScenarioSchema(), sets));
}

const SimStream& Find(const SimData& d, const std::string& name) {
  for (const auto& s : d.streams)
    if (s.name == name) return s;
  throw std::runtime_error("no stream " + name);
}

const std::vector<std::pair<Time, Time>>& Intervals(const SimData& d, const std::string& name) {
  for (const auto& a : d.annotations)
    if (a.name == name) return a.intervals;
  throw std::runtime_error("no annotation " + name);
}

double Fact(const SimData& d, const std::string& name) {
  for (const auto& [n, v] : d.facts)
    if (n == name) return v;
  throw std::runtime_error("no fact " + name);
}

/// Period n of a run: [n P, (n+1) P) seconds from the start.
int PeriodOf(const ScenarioSpec& sp, Time stamp) {
  return static_cast<int>(std::floor((ToSeconds(stamp) - sp.start_time) / kPeriod));
}

/// Samples of `s` in each of the first three periods (with `flag`: those with value 1).
std::vector<double> PerPeriod(const ScenarioSpec& sp, const SimStream& s, bool flag = false) {
  std::vector<double> n(3, 0.0);
  for (std::size_t i = 0; i < s.stamps.size(); ++i) {
    const int k = PeriodOf(sp, s.stamps[i]);
    if (k >= 0 && k < 3 && (!flag || s.values[i](0) == 1.0)) n[static_cast<std::size_t>(k)] += 1.0;
  }
  return n;
}

TEST(LongScenario, ThreePeriodsHaveThreeTimesTheHoversAndLidarDetections) {
  const ScenarioSpec one_spec = Spec(), three_spec = Spec({"duration=450"});
  ASSERT_EQ(one_spec.pattern_period, kPeriod);
  const SimData one = Simulate(one_spec), three = Simulate(three_spec);

  // Hover windows: exactly the first period's, shifted by n P.
  const auto& h1 = Intervals(one, "hover_windows");
  const auto& h3 = Intervals(three, "hover_windows");
  ASSERT_EQ(h1.size(), 4u);
  ASSERT_EQ(h3.size(), 3 * h1.size());
  for (std::size_t n = 0; n < 3; ++n)
    for (std::size_t k = 0; k < h1.size(); ++k) {
      EXPECT_EQ(h3[n * 4 + k].first, h1[k].first + FromSeconds(n * kPeriod));
      EXPECT_EQ(h3[n * 4 + k].second, h1[k].second + FromSeconds(n * kPeriod));
    }

  // LiDAR visibility follows from the geometry, which repeats up to the UAV's jitter
  // (a few cm, not periodic): each period has the first one's windows, give or take
  // a scan at an edge. Measured: 490, 490, 490 visible scans.
  const auto& l1 = Intervals(one, "lidar_windows");
  const auto& l3 = Intervals(three, "lidar_windows");
  ASSERT_EQ(l3.size(), 3 * l1.size());
  std::vector<double> visible(3, 0.0);
  for (const auto& [a, b] : l3) visible[static_cast<std::size_t>(PeriodOf(three_spec, a))] += ToSeconds(b - a) * 10.0;
  for (int n = 1; n < 3; ++n) EXPECT_NEAR(visible[n], visible[0], 0.02 * visible[0]) << "period " << n;
  EXPECT_NEAR(Fact(three, "lidar_visible_fraction"), Fact(one, "lidar_visible_fraction"), 0.01);

  // Detections: each period's count is Binomial(V, p) with V ~ 490 visible scans, p = 0.8,
  // the periods independent (each scan draws its own detection). Two periods differ by
  // at most 4 sigma = 4 sqrt(2 V p (1-p)) (~50, 13 %); the three-period total is within
  // 4 sqrt(6 V p (1-p)) (~87, 7.5 %) of three times the one-period count (the first
  // period is shared, so D3 - 3 D1 = D_1 + D_2 - 2 D_0 has variance 6 V p (1-p)).
  const double p = one_spec.lidar.detection_probability, V = visible[0];
  const std::vector<double> d = PerPeriod(three_spec, Find(three, "lidar"));
  const double d1 = static_cast<double>(Find(one, "lidar").stamps.size());
  const double d3 = static_cast<double>(Find(three, "lidar").stamps.size());
  EXPECT_EQ(d[0], d1);  // the first period is the one-period run
  for (int n = 1; n < 3; ++n) EXPECT_NEAR(d[n], d[0], 4.0 * std::sqrt(2.0 * V * p * (1 - p))) << "period " << n;
  EXPECT_NEAR(d3, 3.0 * d1, 4.0 * std::sqrt(6.0 * V * p * (1 - p)));

  // Hover reports "on": the plateaus' reports (the same number in each period, up to one
  // report at each of the 8 edges) flipped at false_rate over N = 1500 reports per period
  // (Binomial(N, q), q = 0.005): D3 - 3 D1 within 4 sqrt(6 N q) + 2 x 8.
  const double q = one_spec.hover_flag.false_rate, N = kPeriod * one_spec.hover_flag.rate_hz;
  const double on1 = PerPeriod(one_spec, Find(one, "hover"), true)[0];
  const std::vector<double> on3 = PerPeriod(three_spec, Find(three, "hover"), true);
  EXPECT_EQ(on3[0], on1);
  EXPECT_NEAR(on3[0] + on3[1] + on3[2], 3.0 * on1, 4.0 * std::sqrt(6.0 * N * q) + 16.0);

  // LiDAR gaps stay the first period's: the longest is now the one across a period's end
  // (from the last visibility window, ending at 141 s, to the next period's first, from
  // 175.4 s: 34.5 s), where without repetition it ran to the end of the run (309 s).
  EXPECT_LT(Fact(three, "lidar_longest_gap_s"), 40.0);
  EXPECT_LT(Fact(one, "lidar_longest_gap_s"), 30.0);
}

TEST(LongScenario, BeginsWithTheOnePeriodRun) {
  // Each stream draws in sample order, so the first 150 s of a 450 s run are the 150 s run.
  const SimData one = Simulate(Spec()), three = Simulate(Spec({"duration=450"}));
  for (const auto& s : one.streams) {
    const SimStream& l = Find(three, s.name);
    ASSERT_GT(l.stamps.size(), s.stamps.size()) << s.name;
    for (std::size_t i = 0; i < s.stamps.size(); ++i) {
      ASSERT_EQ(l.stamps[i], s.stamps[i]) << s.name << " #" << i;
      ASSERT_EQ(l.values[i], s.values[i]) << s.name << " #" << i;
    }
  }
}

TEST(LongScenario, LidarWindowsRecurWithThePattern) {
  const ScenarioSpec sp = Spec({"duration=450", "lidar.visibility=windows", "lidar.windows=[30, 40]",
                                "lidar.detection_probability=1"});
  const SimData d = Simulate(sp);
  const SimStream& li = Find(d, "lidar");
  ASSERT_EQ(li.stamps.size(), 300u);  // 100 scans in [30, 40) + n 150 s, n = 0, 1, 2
  for (Time stamp : li.stamps) {
    const double t = ToSeconds(stamp) - sp.start_time;
    const double in_period = t - PeriodOf(sp, stamp) * kPeriod;
    EXPECT_GE(in_period, 30.0 - 1e-9) << t;
    EXPECT_LT(in_period, 40.0 - 1e-9) << t;
  }
}

TEST(LongScenario, PatternPeriodZeroKeepsTheWindowsOnce) {
  const ScenarioSpec sp = Spec({"duration=450", "pattern_period=0"});
  const SimData d = Simulate(sp);
  EXPECT_EQ(Intervals(d, "hover_windows").size(), 4u);
  // The UAV then follows right above the UGV after 150 s, out of the LiDAR's view.
  const std::vector<double> n = PerPeriod(sp, Find(d, "lidar"));
  EXPECT_GT(n[0], 300.0);
  EXPECT_EQ(n[1] + n[2], 0.0);
}

TEST(LongScenario, APeriodTooShortForTheHoverWindowsIsRefused) {
  // The default windows take 131 s from the first rising ramp (20.5 s) to the end of the
  // last catch-up (151.5 s).
  EXPECT_NO_THROW(Spec({"pattern_period=131"}));
  try {
    Spec({"pattern_period=130"});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("pattern_period"), std::string::npos) << m;
    EXPECT_NE(m.find("131 s"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace kestrel::sim
