// Measurements fall between states. At 2 m/s, applying a position fix taken
// 40 ms after a state to that state (nearest association) shifts the estimate
// by 8 cm; predicting the state at the fix's own time (exact association, the
// default) removes that error.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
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
