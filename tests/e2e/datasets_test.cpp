// The recordings of ../shared/data, read as they are by the pipelines in
// configs/datasets (docs/datasets.md). The data is found through
// KESTREL_DATA_DIR or ../shared/data beside the repository; without it the
// tests skip and say so.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdlib>
#include <filesystem>
#include <algorithm>
#include <map>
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
  // Found at set-up from the topic's first message, at the key, before anything runs.
  EXPECT_NE(r.output.find("robot_localization_test1.yaml:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("bodies.husky.motion.topic: topic '/imu/data': its first message's frame is 'imu_link', "
                          "not the body frame base_link"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("add sensor_frame: imu_link to bodies.husky.motion"), std::string::npos) << r.output;
  const auto v = test::RunCommand(Kestrel() + " validate " + KESTREL_SOURCE_DIR +
                                  "/configs/datasets/robot_localization_test1.yaml --set data.file=" + bag +
                                  " --set bodies.husky.motion.sensor_frame=null");
  EXPECT_NE(v.exit_code, 0);
  EXPECT_NE(v.output.find("its first message's frame is 'imu_link'"), std::string::npos) << v.output;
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

/// Rows of a CSV with a header, as name -> column.
std::map<std::string, std::vector<double>> Columns(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream h(line);
  for (std::string c; std::getline(h, c, ',');) names.push_back(c);
  std::map<std::string, std::vector<double>> out;
  while (std::getline(in, line)) {
    std::stringstream r(line);
    std::size_t k = 0;
    for (std::string c; std::getline(r, c, ',') && k < names.size(); ++k) out[names[k]].push_back(std::stod(c));
  }
  return out;
}

/// 3D RMS of the smoothed states against the RTK (East, North, -Down), inside [from, to) and over all.
std::pair<double, double> RtkRms(const std::string& states_csv, const std::string& gt_csv, double from, double to) {
  auto a = Columns(test::ReadText(states_csv));
  auto g = Columns(test::ReadText(gt_csv));
  const auto& tg = g["time"];
  auto interp = [&](const std::vector<double>& v, double t) {
    std::size_t j = std::upper_bound(tg.begin(), tg.end(), t) - tg.begin();
    j = std::min(std::max<std::size_t>(j, 1), tg.size() - 1);
    const double w = (t - tg[j - 1]) / (tg[j] - tg[j - 1]);
    return (1 - w) * v[j - 1] + w * v[j];
  };
  double sw = 0, sa = 0;
  long nw = 0, na = 0;
  for (std::size_t i = 0; i < a["t"].size(); ++i) {
    const double t = a["t"][i];
    if (t < tg.front() || t > tg.back()) continue;
    const Eigen::Vector3d e(a["px"][i] - interp(g["East"], t), a["py"][i] - interp(g["North"], t),
                            a["pz"][i] + interp(g["Down"], t));
    sa += e.squaredNorm(), ++na;
    if (t - tg.front() >= from && t - tg.front() < to) sw += e.squaredNorm(), ++nw;
  }
  return {std::sqrt(sw / std::max(nw, 1L)), std::sqrt(sa / std::max(na, 1L))};
}

// docs/datasets.md section 3: an 8 s RTK outage, smoothed through by the batch (measured on
// StraightLine/path_2: 0.074 m inside the outage, 0.060 m over the path; bounds 2x).
TEST(AnsflQuadrotor, TheBatchSmoothsThroughAnEightSecondRtkOutage) {
  const std::string path = DataDir() + "/ansfl-quadrotor-mimu-rtk/StraightLine/path_2";
  if (!std::filesystem::exists(path + "/IMU_1.csv")) GTEST_SKIP() << "no data: " << path << " (set KESTREL_DATA_DIR)";
  test::TempDir dir;
  const auto r = test::RunCommand(Kestrel() + " run " + KESTREL_SOURCE_DIR + "/configs/datasets/ansfl_quadrotor.yaml" +
                                  " --set data.dir=" + path +
                                  " --set streams.rtk_gap.from_s=3.5 --set streams.rtk_gap.to_s=11.5 -o " + dir.File("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto [in_outage, over_path] = RtkRms(dir.File("out/states_drone.csv"), path + "/GT.csv", 3.5, 11.5);
  EXPECT_LT(in_outage, 0.15);
  EXPECT_LT(over_path, 0.12);
  auto s = nlohmann::json::parse(test::ReadText(dir.File("out/summary.json")));
  EXPECT_EQ(s["streams"]["rtk_gap"]["dropped"]["in the outage"], 8);
  EXPECT_EQ(s["streams"]["rtk_1hz"]["emitted"], 15);
}

// Plain dead reckoning through the same outage: only the fixes before it (a time_window
// instead of the outage), so the IMU alone carries the state for 8 s. Measured 5.89 m RMS
// in the outage on path_2 (80 times the smoothed 0.074 m); bounds 2-12 m.
TEST(AnsflQuadrotor, DeadReckoningThroughTheOutageDrifts) {
  const std::string path = DataDir() + "/ansfl-quadrotor-mimu-rtk/StraightLine/path_2";
  if (!std::filesystem::exists(path + "/IMU_1.csv")) GTEST_SKIP() << "no data: " << path << " (set KESTREL_DATA_DIR)";
  test::TempDir dir;
  const auto r = test::RunCommand(Kestrel() + " run " + KESTREL_SOURCE_DIR + "/configs/datasets/ansfl_quadrotor.yaml" +
                                  " --set data.dir=" + path + " --set streams.rtk_gap.plugin=time_window" +
                                  " --set streams.rtk_gap.from_s=0 --set streams.rtk_gap.to_s=3.5 -o " + dir.File("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto [in_outage, over_path] = RtkRms(dir.File("out/states_drone.csv"), path + "/GT.csv", 3.5, 11.5);
  EXPECT_GT(in_outage, 2.0);
  EXPECT_LT(in_outage, 12.0);
  auto s = nlohmann::json::parse(test::ReadText(dir.File("out/summary.json")));
  EXPECT_EQ(s["streams"]["rtk_gap"]["emitted"], 4);  // the fixes at 0, 1, 2 and 3 s
}

// The Horizontal path's IMU clock: with the full-rate RTK as priors, the fit is good only with the
// IMU's stamps moved 0.76 s earlier (measured: RTK chi2/dof 0.49 at -0.76 s, 24 at 0, 7.6 at +0.3).
TEST(AnsflQuadrotor, TheHorizontalPathsClockOffset) {
  const std::string path = DataDir() + "/ansfl-quadrotor-mimu-rtk/Horizontal/path_1";
  if (!std::filesystem::exists(path + "/IMU_1.csv")) GTEST_SKIP() << "no data: " << path << " (set KESTREL_DATA_DIR)";
  test::TempDir dir;
  auto chi2 = [&](const std::string& offset) {
    const std::string out = dir.File("o" + offset);
    const auto r = test::RunCommand(Kestrel() + " run " + KESTREL_SOURCE_DIR + "/configs/datasets/ansfl_quadrotor.yaml" +
                                    " --set data.dir=" + path + " --set factors.rtk.topic=rtk" +
                                    " --set data.topics./dot/imu.time_offset_s=" + offset +
                                    " --set data.topics./dot/attitude.time_offset_s=" + offset + " -o " + out);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(test::ReadText(out + "/summary.json"))["factors"]["rtk"]["chi2_per_dof"].get<double>();
  };
  EXPECT_LT(chi2("-0.76"), 1.0);
  EXPECT_GT(chi2("0"), 10.0);
}

// docs/datasets.md section 2: the foot-mounted IMU, zero-velocity updates from Kestrel's SHOE.
// The detector, run as PyShoe runs it, reproduces PyShoe's stored output (zv_shoe_opt) sample for
// sample; against the Vicon stance labels its precision is 0.996 and recall 0.448 (it flags 27 %
// of the samples, the labels 61 %). Measured 3D RMS after the SE(3) alignment: 0.125 m (PyShoe's
// own metric 0.035 m beside its 0.032 m); the bound is 0.16 m.
TEST(PyshoeViconZupt, KestrelsShoeReproducesPyShoesAndLocatesTheFoot) {
  const std::string file = DataDir() + "/pyshoe-vicon-zupt/data/vicon/processed/2017-11-22-11-22-03.mat";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no data: " << file << " (set KESTREL_DATA_DIR)";
  test::TempDir dir;
  const auto r = test::RunCommand(
      Kestrel() + " run " + KESTREL_SOURCE_DIR + "/configs/datasets/pyshoe_vicon_zupt.yaml -q --set data.file=" + file +
      " --set streams.pyshoe.plugin=stationary_detector --set streams.pyshoe.input=/imu"
      " --set streams.pyshoe.windowing=blocks --set streams.pyshoe.sigma_accel=0.00098"
      " --set streams.pyshoe.sigma_gyro=8.7266463e-5 --set streams.pyshoe.gravity=9.8029"
      " --set streams.pyshoe.threshold=2.75e+6 --set streams.pyshoe.reference=/zv_shoe -o " + dir.File("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto s = nlohmann::json::parse(test::ReadText(dir.File("out/summary.json")));
  const auto& exact = s["streams"]["pyshoe"]["reference"];
  EXPECT_EQ(exact["compared"], 6490);
  EXPECT_EQ(exact["false_positive"], 0);
  EXPECT_EQ(exact["false_negative"], 0);
  const auto& labels = s["streams"]["shoe"]["reference"];
  EXPECT_EQ(labels["topic"], "/zv_vicon");
  EXPECT_NEAR(labels["precision"].get<double>(), 0.996, 0.001);
  EXPECT_NEAR(labels["recall"].get<double>(), 0.448, 0.001);
  EXPECT_EQ(s["bodies"]["foot"]["metrics"]["alignment"], "se3");
  EXPECT_LT(s["bodies"]["foot"]["metrics"]["position_m"]["3d"]["rms"].get<double>(), 0.16);
}

// docs/performance.md section 11: fixed-lag updates on the real recordings end
// when they have converged. Before the window solver judged its tolerances on
// refused steps too, pyshoe took 7.4 iterations per update with 2,033 of 3,245
// updates at their budget of 10, and ansfl 7.3 with 272 of 479 (an
// `update_budget` warning on a good estimate). Measured now: 1.12 and 1.39
// iterations per update, 0 and 2 updates at the budget; smoothed 3D RMS 0.1247
// and 0.3818 m, as before. Bounds: 2 iterations per update, 1 % of the updates
// at the budget, the RMS plus about 15 %.
struct RecordingCase {
  const char* config;
  const char* data;  ///< under DataDir()
  const char* data_key;
  const char* body;
  double max_rms;
};
// Named by its config in test names (not as the struct's bytes).
void PrintTo(const RecordingCase& c, std::ostream* os) { *os << c.config; }
class FixedLagOnRecordings : public ::testing::TestWithParam<RecordingCase> {};

TEST_P(FixedLagOnRecordings, UpdatesEndWhenConvergedNotAtTheirBudget) {
  const RecordingCase& c = GetParam();
  const std::string data = DataDir() + "/" + c.data;
  if (!std::filesystem::exists(data)) GTEST_SKIP() << "no data: " << data << " (set KESTREL_DATA_DIR)";
  test::TempDir dir;
  const auto r = test::RunCommand(Kestrel() + " run " + KESTREL_SOURCE_DIR + "/configs/datasets/" + c.config +
                                  " -q --set " + c.data_key + "=" + data + " --set estimator.type=fixed_lag -o " +
                                  dir.File("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = nlohmann::json::parse(test::ReadText(dir.File("out/summary.json")));
  const double updates = s["estimator"]["updates"].get<double>();
  ASSERT_GT(updates, 100);
  EXPECT_LE(s["estimator"]["update_iterations"].get<double>() / updates, 2.0) << s["estimator"].dump();
  EXPECT_LE(s["health"]["budget_hits"].get<double>(), 0.01 * updates) << s["health"].dump();
  for (const auto& f : s["health"]["findings"]) EXPECT_NE(f["check"], "update_budget") << f.dump();
  EXPECT_LT(s["bodies"][c.body]["metrics"]["position_m"]["3d"]["rms"].get<double>(), c.max_rms);
}

INSTANTIATE_TEST_SUITE_P(
    Recordings, FixedLagOnRecordings,
    ::testing::Values(RecordingCase{"pyshoe_vicon_zupt.yaml", "pyshoe-vicon-zupt/data/vicon/processed/2017-11-22-11-22-03.mat",
                                    "data.file", "foot", 0.145},
                      RecordingCase{"ansfl_quadrotor.yaml", "ansfl-quadrotor-mimu-rtk/StraightLine/path_1", "data.dir",
                                    "drone", 0.44}),
    [](const ::testing::TestParamInfo<RecordingCase>& i) { return i.index == 0 ? std::string("pyshoe") : std::string("ansfl"); });

}  // namespace
}  // namespace kestrel
