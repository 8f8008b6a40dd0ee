// The two estimators on the figure-of-eight example, against simulated truth,
// and the solution health checks as a user meets them (exit statuses).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>

#include "test_support.hpp"

namespace kestrel {
namespace {

using nlohmann::json;

class Estimators : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir();
    auto sim = test::RunCommand(std::string(KESTREL_SIM_BIN) + " --seed 7 --duration 60 -o " + dir_->File("data"));
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
  }
  static void TearDownTestSuite() { delete dir_; }
  static test::CommandResult Run(const std::string& name, const std::string& args) {
    return test::RunCommand(std::string(KESTREL_BIN) + " run " + KESTREL_SOURCE_DIR +
                            "/examples/figure8/pipeline.yaml -q --set data.dir=" + dir_->File("data") + " " + args +
                            " -o " + dir_->File(name));
  }
  static json Summary(const std::string& name) { return json::parse(test::ReadText(dir_->File(name) + "/summary.json")); }
  static double Rms(const json& m) { return m["position_m"]["3d"]["rms"]; }
  static test::TempDir* dir_;
};
test::TempDir* Estimators::dir_ = nullptr;

TEST_F(Estimators, FixedLagSmoothsAsWellAsBatchAndReportsItsRealTimeEstimate) {
  auto batch = Run("batch", "");
  ASSERT_EQ(batch.exit_code, 0) << batch.output;
  auto fl = Run("fl", "--set estimator.type=fixed_lag --set estimator.window_s=3");
  ASSERT_EQ(fl.exit_code, 0) << fl.output;
  const json b = Summary("batch"), f = Summary("fl");
  const double rms_batch = Rms(b["bodies"]["uav"]["metrics"]);
  const double rms_smoothed = Rms(f["bodies"]["uav"]["metrics"]);
  const double rms_realtime = Rms(f["bodies"]["uav"]["realtime_metrics"]);
  RecordProperty("batch_rms_m", std::to_string(rms_batch));
  RecordProperty("fixed_lag_smoothed_rms_m", std::to_string(rms_smoothed));
  RecordProperty("fixed_lag_realtime_rms_m", std::to_string(rms_realtime));
  EXPECT_LT(rms_smoothed, 1.15 * rms_batch) << "smoothed " << rms_smoothed << " batch " << rms_batch;
  EXPECT_GT(rms_realtime, rms_smoothed);  // the newest state has seen less data
  EXPECT_LT(rms_realtime, 0.3);
  EXPECT_EQ(f["estimator"]["type"], "fixed_lag");
  EXPECT_EQ(int(f["estimator"]["updates"]), 601);  // one per state
  EXPECT_GT(int(f["estimator"]["marginalized_states"]), 500);
  EXPECT_GT(double(f["estimator"]["update_latency_ms"]["median"]), 0.0);
  EXPECT_EQ(int(f["bodies"]["uav"]["realtime_states"]), 601);
  EXPECT_EQ(f["health"]["status"], "ok") << f["health"].dump(2);
  EXPECT_NEAR(double(f["factors"]["position"]["chi2_per_dof"]), 1.0, 0.25);
  // Consistency of the newest-state covariance (figure8.yaml has covariance: true):
  // attitude + position, dimension 6; with correct noise models within [0.5, 2] x 6.
  const json& nees = f["bodies"]["uav"]["nees"];
  EXPECT_EQ(int(nees["dimension"]), 6);
  EXPECT_GT(int(nees["samples"]), 590);
  EXPECT_GT(double(nees["mean"]), 3.0);
  EXPECT_LT(double(nees["mean"]), 12.0);
  const std::string rt = test::ReadText(dir_->File("fl") + "/trajectory_uav.realtime.tum");
  EXPECT_EQ(std::count(rt.begin(), rt.end(), '\n'), 601);
  const std::string rtcsv = test::ReadText(dir_->File("fl") + "/states_uav.realtime.csv");
  EXPECT_NE(rtcsv.find(",sig_px,"), std::string::npos);
  EXPECT_NE(rtcsv.find(",nees\n"), std::string::npos);
  // The batch's start-up pass is counted where it belongs.
  EXPECT_GT(int(b["solver"]["initialisation_updates"]), 50);
  EXPECT_EQ(b["health"]["status"], "ok") << b["health"].dump(2);
}

TEST_F(Estimators, ADivergedEstimateIsAnErrorWithItsOwnExitStatus) {
  // The figure eight flies at up to ~3 m/s: a 0.5 m/s limit declares it diverged.
  for (const char* type : {"batch", "fixed_lag"}) {
    const std::string name = std::string("div_") + type;
    auto r = Run(name, std::string("--set estimator.type=") + type + " --set estimator.health.max_speed=0.5");
    EXPECT_EQ(r.exit_code, 3) << r.output;
    EXPECT_NE(r.output.find("health: state of uav at"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("estimator.health.max_speed = 0.5 m/s"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("error: the estimate diverged"), std::string::npos) << r.output;
    const json s = Summary(name);  // what was computed is kept, marked as diverged
    EXPECT_EQ(s["health"]["status"], "diverged");
    EXPECT_EQ(s["health"]["findings"][0]["check"], "speed");
  }
}

TEST_F(Estimators, StrictTurnsHealthWarningsIntoFailure) {
  // An impossible chi2/dof band makes the position instance a warning.
  const std::string band = "--set estimator.health.chi2_per_dof=[0.999,1.001]";
  auto lax = Run("lax", band);
  EXPECT_EQ(lax.exit_code, 0) << lax.output;
  EXPECT_NE(lax.output.find("health: factor 'position': chi2/dof"), std::string::npos) << lax.output;
  EXPECT_EQ(Summary("lax")["health"]["status"], "warnings");
  auto strict = Run("strict", band + " --strict");
  EXPECT_EQ(strict.exit_code, 5) << strict.output;
  EXPECT_NE(strict.output.find("--strict: 1 health warning"), std::string::npos) << strict.output;
}

TEST_F(Estimators, EstimatorSettingsAreValidated) {
  auto r = Run("bad", "--set estimator.type=kalman --set estimator.window_s=0 --set estimator.update.max_iterations=0");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("estimator.type"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("estimator.window_s"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("estimator.update.max_iterations"), std::string::npos) << r.output;
}

namespace {
long Lines(const std::string& text) { return std::count(text.begin(), text.end(), '\n'); }
bool HasPendingFile(const std::string& dir) {
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
  return false;
}
}  // namespace

TEST_F(Estimators, FixedLagHoldsOnlyItsWindowAndStreamsEveryStateToTheOutputs) {
  auto fl = Run("fl_window", "--set estimator.type=fixed_lag --set estimator.window_s=1");
  ASSERT_EQ(fl.exit_code, 0) << fl.output;
  auto batch = Run("batch_window", "");
  ASSERT_EQ(batch.exit_code, 0) << batch.output;
  const json f = Summary("fl_window"), b = Summary("batch_window");
  // The marginalised states left the graph: at most the window (1 s at 10 Hz,
  // stretched over the last three position fixes at 1 Hz) is held at once.
  const long peak = f["estimator"]["graph"]["peak_states"];
  EXPECT_GT(peak, 10);
  EXPECT_LT(peak, 60) << f["estimator"].dump(2);
  EXPECT_LT(long(f["estimator"]["graph"]["peak_factors"]), 600);
  // ... and every one of the 601 states reached the outputs, in order.
  EXPECT_EQ(int(f["bodies"]["uav"]["states"]), 601);
  const std::string tum = test::ReadText(dir_->File("fl_window") + "/trajectory_uav.tum");
  EXPECT_EQ(Lines(tum), 601);
  EXPECT_EQ(Lines(test::ReadText(dir_->File("fl_window") + "/states_uav.csv")), 602);  // with its header
  EXPECT_EQ(int(f["bodies"]["uav"]["metrics"]["samples"]), int(b["bodies"]["uav"]["metrics"]["samples"]));
  EXPECT_FALSE(HasPendingFile(dir_->File("fl_window")));
  // The batch holds every state until its final solve.
  EXPECT_EQ(long(b["estimator"]["graph"]["peak_states"]), 601);
}

TEST_F(Estimators, ARunThatFailsMidwayLeavesThePreviousOutputsAndNoPendingFiles) {
  const std::string out = dir_->File("fails_midway");
  auto good = Run("fails_midway", "--set estimator.type=fixed_lag");
  ASSERT_EQ(good.exit_code, 0) << good.output;
  const std::string before = test::ReadText(out + "/trajectory_uav.tum");
  // The same data with a broken IMU row 30 s in (the data start at 100 s):
  // the run streams its first 30 s of states, then fails.
  const std::string bad = dir_->File("bad_data");
  std::filesystem::create_directories(bad);
  for (const auto& e : std::filesystem::directory_iterator(dir_->File("data")))
    std::filesystem::copy_file(e.path(), bad + "/" + e.path().filename().string());
  std::string imu = test::ReadText(bad + "/imu.csv");
  const std::size_t at = imu.find("\n130.000000000,");
  ASSERT_NE(at, std::string::npos);
  imu.insert(at + 1, "129.999000000,not-a-number,0,0,0,0,0\n");
  test::WriteText(bad + "/imu.csv", imu);
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " run " + KESTREL_SOURCE_DIR +
                            "/examples/figure8/pipeline.yaml -q --set data.dir=" + bad +
                            " --set estimator.type=fixed_lag -o " + out);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("imu.csv"), std::string::npos) << r.output;
  EXPECT_EQ(test::ReadText(out + "/trajectory_uav.tum"), before);
  EXPECT_FALSE(HasPendingFile(out));
}

}  // namespace
}  // namespace kestrel
