// Variables beyond the states through whole pipelines (issue 11): a position sensor's
// clock offset, estimated, on the figure-of-eight at about 2 m/s.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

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

}  // namespace
}  // namespace kestrel
