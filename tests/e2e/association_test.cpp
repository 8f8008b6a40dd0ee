// Measurements fall between states. At 2 m/s, applying a position fix taken
// 40 ms after a state to that state (nearest association) shifts the estimate
// by 8 cm; predicting the state at the fix's own time (exact association, the
// default) removes that error.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <algorithm>
#include <vector>
#include <sstream>

#include "test_support.hpp"

namespace kestrel {
namespace {

double PositionRms(const std::string& out) {
  auto s = nlohmann::json::parse(test::ReadText(out + "/summary.json"));
  return s["bodies"]["uav"]["metrics"]["position_m"]["3d"]["rms"];
}

TEST(Association, ExactTimeRemovesTheRoundingErrorAt2MetresPerSecond) {
  test::TempDir dir;
  auto sim = test::RunCommand(std::string(KESTREL_SIM_BIN) +
                              " --shape line --duration 20 --position-offset 0.04 --position-sigma 0"
                              " --accel-noise 0 --gyro-noise 0 --accel-bias-rw 0 --gyro-bias-rw 0 --bias-scale 0 -o " +
                              dir.File("data"));
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const std::string run = std::string(KESTREL_BIN) + " run " + KESTREL_SOURCE_DIR +
                          "/examples/figure8/pipeline.yaml -q --set estimator.covariance=false --set data.dir=" +
                          dir.File("data");
  auto exact = test::RunCommand(run + " -o " + dir.File("exact"));
  ASSERT_EQ(exact.exit_code, 0) << exact.output;
  auto nearest = test::RunCommand(run + " --set factors.position.association=nearest -o " + dir.File("nearest"));
  ASSERT_EQ(nearest.exit_code, 0) << nearest.output;
  const double e = PositionRms(dir.File("exact")), n = PositionRms(dir.File("nearest"));
  RecordProperty("exact_rms_m", std::to_string(e));
  RecordProperty("nearest_rms_m", std::to_string(n));
  EXPECT_LT(e, 0.01);                 // association error below 1 cm
  EXPECT_NEAR(n, 2.0 * 0.04, 0.02);   // speed x offset
}

}  // namespace
}  // namespace kestrel

namespace kestrel {
namespace {

// Position fixes after the IMU stops are not predicted across the gap: they
// are counted as skipped, and the trajectory keeps its accuracy.
TEST(Association, MeasurementsPastTheMotionDataAreSkipped) {
  test::TempDir dir;
  auto sim = test::RunCommand(std::string(KESTREL_SIM_BIN) + " --seed 2 --duration 40 -o " + dir.File("data"));
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  // Cut the IMU at 130 s (30 s of data; positions go on to 140 s).
  std::istringstream in(test::ReadText(dir.File("data/imu.csv")));
  std::string line, cut;
  while (std::getline(in, line)) {
    if (!cut.empty() && std::stod(line.substr(0, line.find(','))) > 130.0) break;
    cut += line + "\n";
  }
  test::WriteText(dir.File("data/imu.csv"), cut);
  const std::string out = dir.File("out");
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " run " + KESTREL_SOURCE_DIR +
                            "/examples/figure8/pipeline.yaml -q --set estimator.covariance=false --set data.dir=" +
                            dir.File("data") + " -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto s = nlohmann::json::parse(test::ReadText(out + "/summary.json"));
  EXPECT_EQ(int(s["bodies"]["uav"]["states"]), 301);
  const auto& skipped = s["factors"]["position"]["skipped"];
  ASSERT_TRUE(skipped.contains("no motion data at the measurement time of uav")) << skipped.dump();
  // 100 fixes after 130 s; the one at 130.1 s is within a state period of the last sample.
  EXPECT_EQ(int(skipped["no motion data at the measurement time of uav"]), 99);
  EXPECT_LT(double(s["bodies"]["uav"]["metrics"]["position_m"]["3d"]["max"]), 0.2);
}

}  // namespace
}  // namespace kestrel

namespace kestrel {
namespace {

// A report and a state of the same stamp: the hover factor decides the state by the report
// at its stamp whichever of the two the source delivers first (the csv source orders equal
// stamps by topic name, so a flag topic named before or after the IMU's used to decide the
// state at a transition by the report before). Flags at every IMU sample, hover in [10, 20) s.
TEST(Association, AHoverReportAtAStatesStampDecidesItInEitherOrder) {
  test::TempDir dir;
  auto sim = test::RunCommand(std::string(KESTREL_SIM_BIN) + " --seed 5 --duration 30 -o " + dir.File("data"));
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  std::istringstream imu(test::ReadText(dir.File("data/imu.csv")));
  std::string line, flags = "t,value\n";
  std::getline(imu, line);  // header
  double first = -1;
  while (std::getline(imu, line)) {
    const std::string stamp = line.substr(0, line.find(','));
    const double t = std::stod(stamp);
    if (first < 0) first = t;
    flags += stamp + "," + (t - first >= 10 && t - first < 20 ? "1" : "0") + "\n";
  }
  test::WriteText(dir.File("data/flags.csv"), flags);
  auto run = [&](const std::string& topic, const std::string& out) {
    auto r = test::RunCommand(std::string(KESTREL_BIN) + " run " + KESTREL_SOURCE_DIR +
                              "/examples/figure8/pipeline.yaml -q --set estimator.covariance=false --set data.dir=" +
                              dir.File("data") + " --set 'data.topics." + topic + "={file: flags.csv, type: flag}'" +
                              " --set 'factors.hover={plugin: hover, body: uav, topic: " + topic + ", sigma: 0.05}' -o " +
                              dir.File(out));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(test::ReadText(dir.File(out + "/summary.json")));
  };
  const auto before = run("/a/hover", "before"), after = run("/z/hover", "after");
  // States at 10 Hz from the first IMU sample: 10.0 ... 19.9 s are inside, 100 of them.
  EXPECT_EQ(before["factors"]["hover"]["factors"], 100);
  EXPECT_EQ(after["factors"]["hover"]["factors"], 100);
  // The same factors on the same states; only the moment they join the graph differs, which
  // moves the batch's start, not its minimum.
  auto positions = [&](const std::string& out) {
    std::istringstream in(test::ReadText(dir.File(out + "/trajectory_uav.tum")));
    std::vector<Eigen::Vector3d> p;
    double t, x, y, z, q[4];
    while (in >> t >> x >> y >> z >> q[0] >> q[1] >> q[2] >> q[3]) p.emplace_back(x, y, z);
    return p;
  };
  const auto a = positions("before"), b = positions("after");
  ASSERT_EQ(a.size(), b.size());
  double worst = 0;
  for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, (a[k] - b[k]).norm());
  RecordProperty("max_position_difference_m", std::to_string(worst));
  EXPECT_LT(worst, 1e-4) << "the trajectories differ with the flag topic's name";
}

}  // namespace
}  // namespace kestrel
