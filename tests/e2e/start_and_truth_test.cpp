// A start without truth (initial.from: sensors) and a truth without attitude
// (a position truth topic, with and without an alignment), through the engine.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "kestrel/so3.hpp"
#include "test_support.hpp"

namespace kestrel {
namespace {

// A still IMU at roll 10, pitch -5 deg (ENU, z up) with a gyro bias; position fixes at (1, 2, 3).
void WriteStillData(const test::TempDir& dir, double rate_z) {
  const Eigen::Matrix3d R = so3::FromRollPitchYaw(10 * M_PI / 180, -5 * M_PI / 180, 0);
  const Eigen::Vector3d f = R.transpose() * Eigen::Vector3d(0, 0, 9.81), bg(0.01, -0.02, 0.005);
  std::ofstream imu(dir.File("imu.csv")), pos(dir.File("position.csv"));
  imu.precision(12);
  imu << "t,ax,ay,az,wx,wy,wz\n";
  for (int k = 0; k <= 800; ++k) {
    const double wz = rate_z * std::sin(3.0 * k / 200.0);  // a turning IMU when rate_z > 0
    imu << 10 + k / 200.0 << "," << f.x() << "," << f.y() << "," << f.z() << "," << bg.x() << "," << bg.y() << ","
        << bg.z() + wz << "\n";
  }
  pos << "t,x,y,z\n";
  for (int k = 0; k <= 4; ++k) pos << 10 + k << ",1,2,3\n";
  pos << "14,1,2,3\n";  // an exact duplicate of the last row (duplicates: drop_exact)
  test::WriteText(dir.File("p.yaml"),
                  "kestrel: 1\nname: still\n"
                  "data: {source: csv, dir: ., topics: {/imu: {file: imu.csv, type: imu}, "
                  "/fix: {file: position.csv, type: position, duplicates: drop_exact}}}\n"
                  "bodies:\n  b:\n    motion: {plugin: imu_preintegration, topic: /imu, gravity: [0, 0, -9.81]}\n"
                  "    states: {rate_hz: 10}\n"
                  "    initial: {from: sensors, still_s: 1, attitude_rpy_deg: [0, 0, 30], position_from: /fix}\n"
                  "    prior: {attitude_deg: 1, position: 0.1, velocity: 0.01}\n"
                  "factors:\n  fix: {plugin: position_prior, body: b, topic: /fix, sigma: 0.1}\n"
                  "outputs: {trajectory: [tum, csv]}\n");
}

TEST(StartFromSensors, LevelsFromTheSpecificForceAndTakesTheGyroBias) {
  test::TempDir dir;
  WriteStillData(dir, 0.0);
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " run " + dir.File("p.yaml") + " -o " + dir.File("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("do not look still"), std::string::npos) << r.output;
  auto s = nlohmann::json::parse(test::ReadText(dir.File("out/summary.json")));
  const std::string note = s["bodies"]["b"]["initial"];
  EXPECT_NE(note.find("roll 10, pitch -5, yaw 30 deg (configured); gyro bias (0.01, -0.02, 0.005) rad/s"),
            std::string::npos) << note;
  EXPECT_NE(note.find("position from /fix"), std::string::npos) << note;
  EXPECT_EQ(s["data_dropped"]["/fix"]["exact duplicate row (duplicates: drop_exact)"], 1);
  // The first state as solved: that attitude, the fix's position, the bias.
  std::istringstream csv(test::ReadText(dir.File("out/states_b.csv")));
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  std::replace(row.begin(), row.end(), ',', ' ');
  std::istringstream in(row);
  std::vector<double> v;
  for (double x; in >> x;) v.push_back(x);
  ASSERT_GE(v.size(), 17u);
  const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
  const Eigen::Quaterniond want(so3::FromRollPitchYaw(10 * M_PI / 180, -5 * M_PI / 180, 30 * M_PI / 180));
  EXPECT_LT(q.angularDistance(want), 1e-3);
  EXPECT_LT((Eigen::Vector3d(v[1], v[2], v[3]) - Eigen::Vector3d(1, 2, 3)).norm(), 1e-3);
  EXPECT_LT((Eigen::Vector3d(v[14], v[15], v[16]) - Eigen::Vector3d(0.01, -0.02, 0.005)).norm(), 1e-3);
}

TEST(StartFromSensors, ANotStillStartIsAWarning) {
  test::TempDir dir;
  WriteStillData(dir, 0.5);
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " run " + dir.File("p.yaml") + " -o " + dir.File("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("bodies.b.initial.from: sensors: the first 1 s of '/imu' do not look still"), std::string::npos)
      << r.output;
  r = test::RunCommand(std::string(KESTREL_BIN) + " run " + dir.File("p.yaml") + " --strict -o " + dir.File("out2"));
  EXPECT_NE(r.exit_code, 0) << r.output;
  r = test::RunCommand(std::string(KESTREL_BIN) + " validate " + dir.File("p.yaml") +
                       " --set bodies.b.initial.yaw_from=/fix");
  EXPECT_NE(r.output.find("bodies.b.initial.yaw_from: topic '/fix' carries position measurements; expected orientation, pose"),
            std::string::npos) << r.output;
}

TEST(StartFromSensors, AttitudeFromAnOrientationTopic) {
  test::TempDir dir;
  WriteStillData(dir, 0.0);
  // An orientation topic (quaternion columns) saying roll 10, pitch -5, yaw -60 deg.
  const Eigen::Quaterniond q(so3::FromRollPitchYaw(10 * M_PI / 180, -5 * M_PI / 180, -60 * M_PI / 180));
  std::ostringstream att;
  att.precision(15);
  att << "t,qx,qy,qz,qw\n10.2," << q.x() << "," << q.y() << "," << q.z() << "," << q.w() << "\n";
  test::WriteText(dir.File("att.csv"), att.str());
  const std::string run = std::string(KESTREL_BIN) + " run " + dir.File("p.yaml") +
                          " --set data.topics./att.file=att.csv --set data.topics./att.type=orientation";
  auto r = test::RunCommand(run + " --set bodies.b.initial.attitude_from=/att -o " + dir.File("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto s = nlohmann::json::parse(test::ReadText(dir.File("out/summary.json")));
  EXPECT_NE(s["bodies"]["b"]["initial"].get<std::string>().find("attitude taken from /att instead"), std::string::npos);
  std::string tum = test::ReadText(dir.File("out/trajectory_b.tum"));
  std::istringstream in(tum.substr(0, tum.find('\n')));
  double t, x, y, z, qx, qy, qz, qw;
  in >> t >> x >> y >> z >> qx >> qy >> qz >> qw;
  EXPECT_LT(Eigen::Quaterniond(qw, qx, qy, qz).angularDistance(q), 2e-3);
  // yaw_from takes only the yaw, on top of the levelling.
  r = test::RunCommand(run + " --set bodies.b.initial.yaw_from=/att -o " + dir.File("out2"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  s = nlohmann::json::parse(test::ReadText(dir.File("out2/summary.json")));
  EXPECT_NE(s["bodies"]["b"]["initial"].get<std::string>().find("yaw -60 deg (from /att)"), std::string::npos)
      << s["bodies"]["b"]["initial"];
  r = test::RunCommand(run + " --set bodies.b.initial.yaw_from=/att --set bodies.b.initial.attitude_from=/att -o " +
                       dir.File("out3"));
  EXPECT_NE(r.output.find("give attitude_from or yaw_from, not both"), std::string::npos) << r.output;
}

TEST(FrameAndGravity, AGravityAgainstTheFrameIsAnError) {
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " validate " + KESTREL_SOURCE_DIR +
                            "/examples/figure8/pipeline.yaml --set frame=ned");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("bodies.uav.motion.gravity: gravity -9.81 along z does not fit frame: ned (z down: gravity "
                          "[0, 0, 9.81]); fix the sign or set frame: enu"),
            std::string::npos) << r.output;
}

// The figure-of-eight with its truth read as positions only.
TEST(PositionTruth, MetricsWithoutAttitudeAndWithAnAlignment) {
  test::TempDir dir;
  auto sim = test::RunCommand(std::string(KESTREL_SIM_BIN) + " --seed 4 --duration 30 -o " + dir.File("data"));
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const std::string run = std::string(KESTREL_BIN) + " run " + KESTREL_SOURCE_DIR + "/examples/figure8/pipeline.yaml" +
                          " --set data.dir=" + dir.File("data");
  auto a = test::RunCommand(run + " -o " + dir.File("pose"));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const std::string pos_truth = " --set data.topics./uav/truth_position.file=truth.csv "
                                "--set data.topics./uav/truth_position.type=position "
                                "--set bodies.uav.truth=/uav/truth_position";
  auto b = test::RunCommand(run + pos_truth + " -o " + dir.File("position"));
  ASSERT_EQ(b.exit_code, 0) << b.output;
  auto c = test::RunCommand(run + pos_truth + " --set bodies.uav.truth_alignment=se3 -o " + dir.File("aligned"));
  ASSERT_EQ(c.exit_code, 0) << c.output;
  auto ja = nlohmann::json::parse(test::ReadText(dir.File("pose/summary.json")))["bodies"]["uav"]["metrics"];
  auto jb = nlohmann::json::parse(test::ReadText(dir.File("position/summary.json")))["bodies"]["uav"]["metrics"];
  auto jc = nlohmann::json::parse(test::ReadText(dir.File("aligned/summary.json")))["bodies"]["uav"]["metrics"];
  // The same positions: the same position errors (to the solver's tolerance: without the truth's
  // attitude the first state starts at initial.attitude_rpy_deg); no attitude errors.
  EXPECT_NEAR(jb["position_m"]["3d"]["rms"].get<double>(), ja["position_m"]["3d"]["rms"].get<double>(), 1e-5);
  EXPECT_TRUE(ja.contains("attitude_rad"));
  EXPECT_FALSE(jb.contains("attitude_rad"));
  EXPECT_EQ(jb["alignment"], "none");
  // Aligned: the least-squares fit can only lower the RMS; the transform is small (same frame).
  EXPECT_EQ(jc["alignment"], "se3");
  EXPECT_LE(jc["position_m"]["3d"]["rms"].get<double>(), jb["position_m"]["3d"]["rms"].get<double>() + 1e-12);
  EXPECT_LT(std::abs(jc["alignment_transform"]["rotation_rpy_deg"][2].get<double>()), 1.0);
  EXPECT_EQ(jc["alignment_transform"]["scale"].get<double>(), 1.0);
}

// initial.from: truth when the IMU starts 0.5 s before the truth: the states start where the truth does.
TEST(PositionTruth, MotionDataBeforeTheTruthIsSkippedAndCounted) {
  test::TempDir dir;
  auto sim = test::RunCommand(std::string(KESTREL_SIM_BIN) + " --seed 4 --duration 10 -o " + dir.File("data"));
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  std::istringstream in(test::ReadText(dir.File("data/truth.csv")));
  std::string line, out;
  int row = 0;
  while (std::getline(in, line))
    if (row++ == 0 || row > 51) out += line + "\n";  // header, then from the 51st sample (0.5 s at 100 Hz)
  test::WriteText(dir.File("data/truth.csv"), out);
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " run " + KESTREL_SOURCE_DIR + "/examples/figure8/pipeline.yaml" +
                            " --set data.dir=" + dir.File("data") + " -o " + dir.File("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto s = nlohmann::json::parse(test::ReadText(dir.File("out/summary.json")));
  EXPECT_EQ(s["factors"]["uav.motion"]["skipped"]["before the truth's first sample (initial.from: truth)"], 100);
  EXPECT_NEAR(s["bodies"]["uav"]["first_state_s"].get<double>(), 100.5, 1e-9);
}

}  // namespace
}  // namespace kestrel
