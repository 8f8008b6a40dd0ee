// Variables beyond the states through whole pipelines (issue 11): a position sensor's
// clock offset, estimated, on the figure-of-eight at about 2 m/s.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "test_support.hpp"

namespace kestrel {
namespace {

class Variables : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir();
    auto sim = test::RunCommand(std::string(KESTREL_SIM_BIN) + " --seed 8 --duration 60 -o " + dir_->File("data"));
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
  }
  static void TearDownTestSuite() { delete dir_; }
  static nlohmann::json Run(const std::string& extra, const std::string& out) {
    auto r = test::RunCommand(std::string(KESTREL_BIN) + " run " + KESTREL_SOURCE_DIR + "/examples/figure8/pipeline.yaml" +
                              " -q --set data.dir=" + dir_->File("data") + " " + extra + " -o " + dir_->File(out));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(test::ReadText(dir_->File(out + "/summary.json")));
  }
  static double Rms(const nlohmann::json& s) { return s["bodies"]["uav"]["metrics"]["position_m"]["3d"]["rms"]; }
  static test::TempDir* dir_;
};
test::TempDir* Variables::dir_ = nullptr;

// The fixes stamped 80 ms late (time_offset_s: 0.08 on the topic moves every stamp): the
// sensor's clock is 80 ms behind, so a fix stamped t was measured at t - 0.08.
TEST_F(Variables, APositionSensorsClockOffsetIsEstimated) {
  const std::string late = "--set data.topics./uav/position.time_offset_s=0.08";
  const double clean = Rms(Run("", "clean"));
  const double ignored = Rms(Run(late, "ignored"));
  const auto s = Run(late + " --set 'variables.fix_clock={type: vector, dim: 1, prior: {sigma: 0.5}}'"
                            " --set factors.position.time_offset=fix_clock",
                     "estimated");
  RecordProperty("clean_rms_m", std::to_string(clean));
  RecordProperty("ignored_rms_m", std::to_string(ignored));
  RecordProperty("estimated_rms_m", std::to_string(Rms(s)));
  const double dt = s["variables"]["fix_clock"]["value"][0], sigma = s["variables"]["fix_clock"]["sigma"][0];
  RecordProperty("offset_s", std::to_string(dt));
  RecordProperty("offset_sigma_s", std::to_string(sigma));
  EXPECT_GT(sigma, 0.0);
  EXPECT_LT(sigma, 0.01);
  EXPECT_LT(std::abs(dt - (-0.08)), 3 * sigma) << dt << " +- " << sigma;
  EXPECT_GT(ignored, clean * 1.3);
  EXPECT_LT(Rms(s), ignored);
  EXPECT_LT(Rms(s), clean * 1.2);
  // A variable of the wrong kind is refused at the key.
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " validate " + KESTREL_SOURCE_DIR +
                            "/examples/figure8/pipeline.yaml --set data.dir=" + dir_->File("data") +
                            " --set 'variables.fix_clock={type: rotation}' --set factors.position.time_offset=fix_clock");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("factors.position.time_offset: variable 'fix_clock' is a rotation; this parameter takes a "
                          "vector of dim 1"), std::string::npos) << r.output;
}

// Fixes of a point 0.6 m from the body's origin (an antenna whose mounting was not
// measured), made from the truth poses at 10 Hz with 2 cm noise: ignoring the lever arm
// biases the track; estimating it recovers the mounting within 3 sigma.
TEST_F(Variables, AnUnknownLeverArmIsEstimated) {
  const Eigen::Vector3d lever(0.3, -0.2, 0.5);
  std::istringstream truth(test::ReadText(dir_->File("data/truth.csv")));
  std::string line, csv = "t,x,y,z\n";
  std::getline(truth, line);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (int row = 0; std::getline(truth, line); ++row) {
    if (row % 10 != 5) continue;  // 10 Hz, between the states
    std::stringstream ls(line);
    std::string stamp, c;
    std::getline(ls, stamp, ',');
    std::vector<double> v;
    while (std::getline(ls, c, ',')) v.push_back(std::stod(c));
    const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    const Eigen::Vector3d p = Eigen::Vector3d(v[0], v[1], v[2]) + q * lever;
    csv += stamp + "," + std::to_string(p.x() + noise(rng)) + "," + std::to_string(p.y() + noise(rng)) + "," +
           std::to_string(p.z() + noise(rng)) + "\n";
  }
  test::WriteText(dir_->File("data/antenna.csv"), csv);
  const std::string antenna = "--set data.topics./uav/position.file=antenna.csv --set factors.position.sigma=0.02";
  const double ignored = Rms(Run(antenna, "lever_ignored"));
  const auto s = Run(antenna + " --set 'variables.antenna={type: vector, dim: 3, prior: {sigma: 1.0}}'"
                               " --set factors.position.lever_arm_from=antenna",
                     "lever_estimated");
  RecordProperty("ignored_rms_m", std::to_string(ignored));
  RecordProperty("estimated_rms_m", std::to_string(Rms(s)));
  const auto& v = s["variables"]["antenna"];
  for (int k = 0; k < 3; ++k) {
    const double value = v["value"][k], sigma = v["sigma"][k];
    RecordProperty("lever_" + std::to_string(k), std::to_string(value) + " +- " + std::to_string(sigma));
    EXPECT_GT(sigma, 0.0);
    EXPECT_LT(sigma, 0.05);
    EXPECT_LT(std::abs(value - lever[k]), 3 * sigma) << "axis " << k << ": " << value << " +- " << sigma;
  }
  EXPECT_LT(Rms(s), 0.5 * ignored);
}

// An IMU turned by (2, -3, 5) deg in its body, on a vehicle whose attitude a
// motion-capture system gives (10 Hz, 0.5 deg) in the body frame: ignoring the
// mounting, the IMU and the attitude fixes disagree by the mounting; estimating it
// recovers the rotation within 3 sigma.
TEST_F(Variables, AnImuMountingRotationIsEstimated) {
  const Eigen::Matrix3d R_BS =
      (Eigen::AngleAxisd(5 * M_PI / 180, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-3 * M_PI / 180, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(2 * M_PI / 180, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  auto rows = [](const std::string& file, auto&& each) {
    std::istringstream in(test::ReadText(file));
    std::string line, out;
    std::getline(in, line);
    for (int row = 0; std::getline(in, line); ++row) {
      std::stringstream ls(line);
      std::string stamp, c;
      std::getline(ls, stamp, ',');
      std::vector<double> v;
      while (std::getline(ls, c, ',')) v.push_back(std::stod(c));
      out += each(row, stamp, v);
    }
    return out;
  };
  auto fmt = [](const std::string& stamp, std::initializer_list<double> values) {
    std::ostringstream os;
    os.precision(10);
    os << stamp;
    for (double x : values) os << "," << x;
    return os.str() + "\n";
  };
  test::WriteText(dir_->File("data/imu_mounted.csv"),
                  "t,ax,ay,az,wx,wy,wz\n" + rows(dir_->File("data/imu.csv"), [&](int, const std::string& t, const std::vector<double>& v) {
                    const Eigen::Vector3d a = R_BS.transpose() * Eigen::Vector3d(v[0], v[1], v[2]);
                    const Eigen::Vector3d w = R_BS.transpose() * Eigen::Vector3d(v[3], v[4], v[5]);
                    return fmt(t, {a.x(), a.y(), a.z(), w.x(), w.y(), w.z()});
                  }));
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.5 * M_PI / 180);
  test::WriteText(dir_->File("data/attitude.csv"),
                  "t,qx,qy,qz,qw\n" + rows(dir_->File("data/truth.csv"), [&](int row, const std::string& t, const std::vector<double>& v) {
                    if (row % 10 != 0) return std::string();  // 10 Hz, at the states
                    const Eigen::Vector3d e(noise(rng), noise(rng), noise(rng));
                    const Eigen::Quaterniond q = Eigen::Quaterniond(v[6], v[3], v[4], v[5]) *
                                                 Eigen::Quaterniond(Eigen::AngleAxisd(e.norm(), e.normalized()));
                    return fmt(t, {q.x(), q.y(), q.z(), q.w()});
                  }));
  const std::string mounted =
      "--set data.topics./uav/imu.file=imu_mounted.csv"
      " --set 'data.topics./uav/attitude={file: attitude.csv, type: orientation}'"
      " --set 'factors.attitude={plugin: orientation_prior, body: uav, topic: /uav/attitude, sigma_deg: [0.5, 0.5, 0.5]}'";
  auto attitude_rms = [](const nlohmann::json& s) {  // deg
    return double(s["bodies"]["uav"]["metrics"]["attitude_rad"]["angle"]["rms"]) * 180 / M_PI;
  };
  const auto ignored = Run(mounted, "mounting_ignored");
  const auto s = Run(mounted + " --set 'variables.imu_mount={type: rotation, prior: {sigma_deg: 10}}'"
                               " --set bodies.uav.motion.mounting=imu_mount",
                     "mounting_estimated");
  RecordProperty("ignored_rms_m", std::to_string(Rms(ignored)));
  RecordProperty("estimated_rms_m", std::to_string(Rms(s)));
  RecordProperty("ignored_attitude_rms_deg", std::to_string(attitude_rms(ignored)));
  RecordProperty("estimated_attitude_rms_deg", std::to_string(attitude_rms(s)));
  const auto& v = s["variables"]["imu_mount"];
  const auto value = v["value"].get<std::vector<double>>();
  const Eigen::Quaterniond q(value[3], value[0], value[1], value[2]);
  // The error as the right perturbation: q = q_true Exp(e), per axis against the 1-sigma.
  const Eigen::AngleAxisd err(Eigen::Quaterniond(R_BS).conjugate() * q);
  const Eigen::Vector3d e = err.angle() * err.axis() * 180 / M_PI;
  for (int k = 0; k < 3; ++k) {
    const double sigma = v["sigma_deg"][k];
    RecordProperty("mounting_error_deg_" + std::to_string(k), std::to_string(e[k]) + " +- " + std::to_string(sigma));
    EXPECT_GT(sigma, 0.0);
    EXPECT_LT(sigma, 0.5);
    EXPECT_LT(std::abs(e[k]), 3 * sigma) << "axis " << k << ": " << e[k] << " +- " << sigma << " deg";
  }
  EXPECT_LT(Rms(s), Rms(ignored));
  EXPECT_LT(attitude_rms(s), 0.5 * attitude_rms(ignored));
}

// A barometer-like altimeter (25 Hz, 5 cm) that reads heights above an unknown level 1.7 m
// below the world's origin: taken as 0, it pulls the track down; with
// reference_height_sigma the altimeter instance declares its own variable (no variables:
// entry) and recovers the level within 3 sigma.
TEST_F(Variables, APluginDeclaredReferenceHeightIsEstimated) {
  std::istringstream truth(test::ReadText(dir_->File("data/truth.csv")));
  std::string line, csv = "t,value\n";
  std::getline(truth, line);
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (int row = 0; std::getline(truth, line); ++row) {
    if (row % 4 != 1) continue;  // 25 Hz
    std::stringstream ls(line);
    std::string stamp, x, y, z;
    std::getline(ls, stamp, ',');
    std::getline(ls, x, ',');
    std::getline(ls, y, ',');
    std::getline(ls, z, ',');
    csv += stamp + "," + std::to_string(std::stod(z) + 1.7 + noise(rng)) + "\n";
  }
  test::WriteText(dir_->File("data/height.csv"), csv);
  const std::string baro =
      "--set 'data.topics./uav/height={file: height.csv, type: scalar}'"
      " --set 'factors.baro={plugin: altimeter, body: uav, topic: /uav/height, sigma: 0.05}'";
  const double ignored = Rms(Run(baro, "reference_ignored"));
  const auto s = Run(baro + " --set factors.baro.reference_height_sigma=5", "reference_estimated");
  RecordProperty("ignored_rms_m", std::to_string(ignored));
  RecordProperty("estimated_rms_m", std::to_string(Rms(s)));
  ASSERT_TRUE(s["variables"].contains("baro.reference_height")) << s["variables"].dump();
  const auto& v = s["variables"]["baro.reference_height"];
  const double h0 = v["value"][0], sigma = v["sigma"][0];
  RecordProperty("reference_height_m", std::to_string(h0) + " +- " + std::to_string(sigma));
  EXPECT_GT(sigma, 0.0);
  EXPECT_LT(sigma, 0.05);
  EXPECT_LT(std::abs(h0 - (-1.7)), 3 * sigma) << h0 << " +- " << sigma;
  EXPECT_LT(Rms(s), 0.5 * ignored);
  EXPECT_NE(test::ReadText(dir_->File("reference_estimated/variables.csv")).find("baro.reference_height,vector,"),
            std::string::npos);
}

}  // namespace
}  // namespace kestrel
