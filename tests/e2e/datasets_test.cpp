// The recordings of ../shared/data, read as they are by the pipelines in
// configs/datasets (docs/datasets.md). The data is found through
// KESTREL_DATA_DIR or ../shared/data beside the repository; without it the
// tests skip and say so.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace kestrel {
namespace {

std::string DataDir() {
  if (const char* d = std::getenv("KESTREL_DATA_DIR")) return d;
  return std::string(KESTREL_SOURCE_DIR) + "/../shared/data";
}

std::string Kestrel() { return KESTREL_BIN; }

/// The last row of a TUM file: stamp, x, y, z.
Eigen::Vector3d FinalPosition(const std::string& tum) {
  std::istringstream in(tum);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') last = line;
  std::istringstream row(last);
  double t = 0;
  Eigen::Vector3d p;
  row >> t >> p.x() >> p.y() >> p.z();
  return p;
}

class RobotLocalizationTest1 : public ::testing::TestWithParam<const char*> {};

// robot_localization's own regression target for this bag (its EKF, IMU + wheel
// odometry, test/test_ekf_localization_node_bag1.test): the final position
// within 1.0452 m of (-40.0454, -76.9988, -2.6974). Measured: 0.33 m (batch
// and fixed-lag); the bound is the measured figure plus a 0.27 m margin, and
// inside the peer's tolerance.
TEST_P(RobotLocalizationTest1, FinalPositionMeetsThePeersTarget) {
  const std::string bag = DataDir() + "/robot-localization-test1-bag/test/test1.bag";
  if (!std::filesystem::exists(bag))
    GTEST_SKIP() << "no data: " << bag << " (set KESTREL_DATA_DIR to the folder holding robot-localization-test1-bag)";
  test::TempDir dir;
  const auto r = test::RunCommand(Kestrel() + " run " + KESTREL_SOURCE_DIR +
                                  "/configs/datasets/robot_localization_test1.yaml --set data.file=" + bag +
                                  " --set estimator.type=" + GetParam() + " -o " + dir.File("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Eigen::Vector3d p = FinalPosition(test::ReadText(dir.File("out") + "/trajectory_husky.tum"));
  const Eigen::Vector3d target(-40.0454, -76.9988, -2.6974);
  EXPECT_LT((p - target).norm(), 0.6) << "final position " << p.transpose();
}

INSTANTIATE_TEST_SUITE_P(Estimators, RobotLocalizationTest1, ::testing::Values("batch", "fixed_lag"));

// Without the IMU's transform the frame ids give it away: a clear error, not a wrong answer.
TEST(RobotLocalizationTest1Frames, AMissingTransformIsNamed) {
  const std::string bag = DataDir() + "/robot-localization-test1-bag/test/test1.bag";
  if (!std::filesystem::exists(bag))
    GTEST_SKIP() << "no data: " << bag << " (set KESTREL_DATA_DIR)";
  test::TempDir dir;
  const std::string run = Kestrel() + " run " + KESTREL_SOURCE_DIR + "/configs/datasets/robot_localization_test1.yaml" +
                          " --set data.file=" + bag + " -o " + dir.File("out");
  auto r = test::RunCommand(run + " --set bodies.husky.motion.sensor_frame=null");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("test1.bag:/imu/data#0: the message's frame is 'imu_link', not the body frame base_link"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("add sensor_frame: imu_link to bodies.husky.motion"), std::string::npos) << r.output;
  r = test::RunCommand(run + " --set bodies.husky.motion.sensor_frame=null --set factors.imu_attitude.sensor_frame=null --set frames=null");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("the transform base_link <- imu_link is missing: declare frames.imu_link"), std::string::npos)
      << r.output;
  r = test::RunCommand(run + " --set bodies.husky.motion.sensor_frame=imu_lnk");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("bodies.husky.motion.sensor_frame: no frame named 'imu_lnk' (did you mean 'imu_link'?)"),
            std::string::npos) << r.output;
}

// docs/datasets.md, "What the GPS fixes do": fused with the IMU's full attitude
// the fixes conflict loudly (measured: gps chi2/dof 1031 with fixed-lag, 481
// batch); with the IMU's attitude as roll/pitch only, GPS, odometry and IMU
// agree (gps 8.5, odometry 0.46) and the track closes near its start (final
// (11.31, -7.05) m fixed-lag, (11.59, -6.92) batch).
TEST(RobotLocalizationTest1Gps, TheFixesExposeTheImuHeading) {
  const std::string bag = DataDir() + "/robot-localization-test1-bag/test/test1.bag";
  if (!std::filesystem::exists(bag))
    GTEST_SKIP() << "no data: " << bag << " (set KESTREL_DATA_DIR)";
  test::TempDir dir;
  auto run = [&](const std::string& mode) {
    const std::string out = dir.File(mode);
    const auto r = test::RunCommand(Kestrel() + " run " + KESTREL_SOURCE_DIR +
                                    "/configs/datasets/robot_localization_test1_gps.yaml --set data.file=" + bag +
                                    " --set estimator.type=fixed_lag --set factors.imu_attitude.mode=" + mode +
                                    " -o " + out);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return std::make_pair(nlohmann::json::parse(test::ReadText(out + "/summary.json")),
                          FinalPosition(test::ReadText(out + "/trajectory_husky.tum")));
  };
  const auto [full, p_full] = run("full");
  EXPECT_EQ(full["health"]["status"], "warnings");
  EXPECT_GT(full["factors"]["gps"]["chi2_per_dof"].get<double>(), 100.0);
  EXPECT_EQ(full["factors"]["gps"]["factors"].get<int>(), 989);
  const auto [tilt, p_tilt] = run("roll_pitch");
  EXPECT_LT(tilt["factors"]["gps"]["chi2_per_dof"].get<double>(), 20.0);
  EXPECT_LT(tilt["factors"]["wheel_odometry"]["chi2_per_dof"].get<double>(), 2.0);
  EXPECT_LT((p_tilt.head<2>() - Eigen::Vector2d(11.31, -7.05)).norm(), 1.0) << p_tilt.transpose();
}

}  // namespace
}  // namespace kestrel
