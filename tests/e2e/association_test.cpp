// Measurements fall between states. At 2 m/s, applying a position fix taken
// 40 ms after a state to that state (nearest association) shifts the estimate
// by 8 cm; predicting the state at the fix's own time (exact association, the
// default) removes that error.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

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
