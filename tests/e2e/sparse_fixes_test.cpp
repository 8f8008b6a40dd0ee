// Sparse fixes (issue 9): a 100 Hz IMU and a position fix only every 10 s,
// as in the GPS/IMU examples users know from other libraries. With a
// 10 s window of one or two fixes, velocity and yaw are left to the marginal
// prior, linearised wherever the start put them: the batch's start-up pass
// ended in a wrong minimum (yaw off by ~1.7 rad, 2.8 m RMS against 0.23 m
// from truth) and the fixed-lag smoother followed it for the whole run.
// The window now reaches back over the last three measurement times
// (estimator.min_epochs, initialization.min_epochs); and a wrong minimum is
// no longer silent: the health check `fit` compares the total chi2 with the
// problem's redundancy.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_support.hpp"

namespace kestrel {
namespace {

using nlohmann::json;

class SparseFixes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir();
    // Seed 1 is one on which the former start failed (seeds 1 and 5 of 1, 2, 4, 5).
    auto sim = test::RunCommand(std::string(KESTREL_SIM_BIN) +
                                " --seed 1 --duration 150 --imu-rate 100 --position-rate 0.1 -o " + dir_->File("data"));
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
  }
  static void TearDownTestSuite() { delete dir_; }
  static test::CommandResult Run(const std::string& name, const std::string& args) {
    return test::RunCommand(std::string(KESTREL_BIN) + " run " + KESTREL_SOURCE_DIR +
                            "/examples/figure8/pipeline.yaml -q --set data.dir=" + dir_->File("data") +
                            " --set estimator.covariance=false " + args + " -o " + dir_->File(name));
  }
  static json Summary(const std::string& name) { return json::parse(test::ReadText(dir_->File(name) + "/summary.json")); }
  static double Rms(const json& s) { return s["bodies"]["uav"]["metrics"]["position_m"]["3d"]["rms"]; }
  static double FinalCost(const json& s) { return s["solver"]["final_cost"]; }
  static bool HasFinding(const json& s, const std::string& check) {
    for (const auto& f : s["health"]["findings"])
      if (f["check"] == check) return true;
    return false;
  }
  /// 3D position RMS of trajectory_uav.tum against truth.csv over states at or after `from_s`.
  static double RmsFrom(const std::string& name, double from_s) {
    std::map<long long, std::array<double, 3>> truth;  // by stamp in ms (truth at 100 Hz holds every state)
    std::ifstream t(dir_->File("data") + "/truth.csv");
    std::string line;
    std::getline(t, line);
    while (std::getline(t, line)) {
      std::replace(line.begin(), line.end(), ',', ' ');
      std::istringstream is(line);
      double s, x, y, z;
      is >> s >> x >> y >> z;
      truth[std::llround(s * 1000)] = {x, y, z};
    }
    std::ifstream e(dir_->File(name) + "/trajectory_uav.tum");
    double sum = 0;
    int n = 0;
    while (std::getline(e, line)) {
      std::istringstream is(line);
      double s, x, y, z;
      if (!(is >> s >> x >> y >> z) || s < from_s) continue;
      auto it = truth.find(std::llround(s * 1000));
      if (it == truth.end()) continue;
      sum += std::pow(x - it->second[0], 2) + std::pow(y - it->second[1], 2) + std::pow(z - it->second[2], 2);
      ++n;
    }
    EXPECT_GT(n, 100) << name;
    return n ? std::sqrt(sum / n) : 1e9;
  }
  static test::TempDir* dir_;
};
test::TempDir* SparseFixes::dir_ = nullptr;

TEST_F(SparseFixes, TheBatchReachesTheMinimumOfTheStartFromTruth) {
  auto truth = Run("truth", "--set bodies.uav.initial.guess=truth");
  ASSERT_EQ(truth.exit_code, 0) << truth.output;
  auto batch = Run("batch", "");
  ASSERT_EQ(batch.exit_code, 0) << batch.output;
  const json t = Summary("truth"), b = Summary("batch");
  RecordProperty("truth_start_rms_m", std::to_string(Rms(t)));
  RecordProperty("batch_rms_m", std::to_string(Rms(b)));
  EXPECT_LT(Rms(t), 0.35);
  EXPECT_LT(Rms(b), 1.05 * Rms(t)) << "batch " << Rms(b) << " from truth " << Rms(t);
  EXPECT_LT(FinalCost(b), 1.01 * FinalCost(t)) << FinalCost(b) << " vs " << FinalCost(t);
  EXPECT_FALSE(HasFinding(b, "fit")) << b["health"].dump(2);
  EXPECT_LT(double(b["health"]["chi2_per_redundancy"]), 1.5);
  // Dead reckoning over 150 s of a 100 Hz IMU is far off: its comparison solve
  // ends far above, and neither its termination nor the start it failed at
  // is a health finding (it is not the answer).
  EXPECT_EQ(b["solver"]["start"], "fixed_lag");
  EXPECT_GT(double(b["solver"]["start_costs"]["predict"]), 1e3 * FinalCost(b));
  EXPECT_EQ(b["health"]["status"], "ok") << b["health"].dump(2);
  // With compare_iterations: 20 that solve is abandoned after 20 iterations, same answer.
  auto quick = Run("batch_quick", "--set estimator.initialization.compare_iterations=20");
  ASSERT_EQ(quick.exit_code, 0) << quick.output;
  const json q = Summary("batch_quick");
  const json& dead_reckoned = q["solver"]["solves"][1];
  EXPECT_EQ(dead_reckoned["termination"], "USER_SUCCESS") << dead_reckoned.dump();
  EXPECT_EQ(int(dead_reckoned["iterations"]), 20);
  EXPECT_EQ(Rms(q), Rms(b));
  EXPECT_EQ(q["health"]["status"], "ok") << q["health"].dump(2);
}

TEST_F(SparseFixes, TheFormerTenSecondPassEndsInAWrongMinimumAndHealthSaysSo) {
  // min_epochs 0: the pass's window is window_s (10 s) alone, as before.
  auto old = Run("old", "--set estimator.initialization.min_epochs=0");
  ASSERT_EQ(old.exit_code, 0) << old.output;
  const json o = Summary("old");
  RecordProperty("old_pass_rms_m", std::to_string(Rms(o)));
  EXPECT_GT(Rms(o), 1.0);
  EXPECT_TRUE(HasFinding(o, "fit")) << o["health"].dump(2);
  EXPECT_GT(double(o["health"]["chi2_per_redundancy"]), 3.0);
  EXPECT_NE(old.output.find("health: the solution fits its measurements badly"), std::string::npos) << old.output;
}

TEST_F(SparseFixes, FixedLagStretchesItsWindowOverThreeFixes) {
  // An update a second (not at every state) keeps the test short; the window is the default 3 s.
  auto fl = Run("fl", "--set estimator.type=fixed_lag --set estimator.update.period_s=1");
  ASSERT_EQ(fl.exit_code, 0) << fl.output;
  auto old = Run("fl_old", "--set estimator.type=fixed_lag --set estimator.update.period_s=1 --set estimator.min_epochs=0");
  ASSERT_EQ(old.exit_code, 0) << old.output;
  // After the first three fixes (30 s), when yaw has become observable.
  const double now = RmsFrom("fl", 130.0), before = RmsFrom("fl_old", 130.0);
  RecordProperty("fixed_lag_rms_after_30s_m", std::to_string(now));
  RecordProperty("fixed_lag_3s_only_rms_after_30s_m", std::to_string(before));
  EXPECT_LT(now, 1.0);     // 0.73 m (the batch: 0.22 m)
  EXPECT_GT(before, 5.0);  // 21 m: yaw never recovered
}

}  // namespace
}  // namespace kestrel
