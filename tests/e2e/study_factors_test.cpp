// The study's factors on a simulated UAV+UGV run (kestrel-uav-ugv-sim, seed 5,
// LiDAR visible in five blocks with 22 s gaps, four hover windows): each
// factor must improve what it is meant to improve.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace kestrel {
namespace {

// The simulator's defaults except LiDAR visibility in fixed blocks (instead of the
// field of view) and no non-line-of-sight UWB ranges; CSV output.
const char* kScenario =
    " --set lidar.visibility=windows --set lidar.windows=[0,15,37.5,52.5,75,90,112.5,127.5,142,150]"
    " --set uwb.nlos_probability=0 --set output.bag=false --set output.csv=true";

class StudyFactors : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir();
    const std::string sim = std::string(KESTREL_UAV_UGV_SIM_BIN) + " --seed 5" + kScenario;
    auto a = test::RunCommand(sim + " -o " + dir_->File("clean"));
    ASSERT_EQ(a.exit_code, 0) << a.output;
  }
  static void TearDownTestSuite() { delete dir_; }

  /// Runs the study pipeline with overrides; returns the UAV metrics.
  static nlohmann::json Run(const std::string& name, const std::string& data, const std::string& overrides) {
    const std::string out = dir_->File("out_" + name);
    auto r = test::RunCommand(std::string(KESTREL_BIN) + " run " + KESTREL_SOURCE_DIR +
                              "/configs/study/uav_ugv.yaml -q --set data.dir=" + dir_->File(data) + " " + overrides +
                              " -o " + out);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    auto s = nlohmann::json::parse(test::ReadText(out + "/summary.json"));
    return s["bodies"]["uav"]["metrics"];
  }
  static double Pos(const nlohmann::json& m) { return m["position_m"]["3d"]["rms"]; }
  static double Vel(const nlohmann::json& m) { return m["velocity_mps"]["3d"]["rms"]; }
  static test::TempDir* dir_;
};
test::TempDir* StudyFactors::dir_ = nullptr;

TEST_F(StudyFactors, UwbRangesWithUgvStatesLowerPositionRms) {
  const double lidar = Pos(Run("lidar", "clean", "--set factors.uwb.enabled=false --set factors.badger.enabled=false"));
  const double uwb = Pos(Run("uwb", "clean", ""));
  RecordProperty("imu_lidar_rms_m", std::to_string(lidar));
  RecordProperty("imu_lidar_uwb_rms_m", std::to_string(uwb));
  EXPECT_LT(uwb, 0.8 * lidar) << "IMU+LiDAR " << lidar << " m, + UWB " << uwb << " m";
}

TEST_F(StudyFactors, HoverDuringTrueHoverLowersVelocityRms) {
  const std::string alt = "--set factors.altimeter.enabled=true";
  const double without = Vel(Run("alt", "clean", alt));
  const double with = Vel(Run("hover", "clean", alt + " --set factors.hover.enabled=true --set factors.hover.sigma=0.05"));
  RecordProperty("velocity_rms_without_hover", std::to_string(without));
  RecordProperty("velocity_rms_with_hover", std::to_string(with));
  EXPECT_LT(with, 0.9 * without) << "without hover " << without << " m/s, with " << with << " m/s";
}

}  // namespace
}  // namespace kestrel
