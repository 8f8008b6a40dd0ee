// The whole pipeline on simulated truth: the figure-of-eight generator writes
// IMU (200 Hz, noise, biases), positions (10 Hz, 0.1 m) and truth; `kestrel
// run` estimates; the test checks the result against truth.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "test_support.hpp"

namespace kestrel {
namespace {

using nlohmann::json;

std::vector<std::vector<double>> ReadCsv(const std::string& path) {
  std::istringstream in(test::ReadText(path));
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

class Figure8 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir();
    auto sim = test::RunCommand(std::string(KESTREL_SIM_BIN) + " --seed 7 --duration 60 -o " + dir_->File("data"));
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
  }
  static void TearDownTestSuite() { delete dir_; }
  static test::TempDir* dir_;
};
test::TempDir* Figure8::dir_ = nullptr;

TEST_F(Figure8, RecoversTrajectoryAttitudeAndBiases) {
  const std::string out = dir_->File("out");
  auto run = test::RunCommand(std::string(KESTREL_BIN) + " run " + KESTREL_SOURCE_DIR +
                              "/examples/figure8/pipeline.yaml --set data.dir=" + dir_->File("data") + " -o " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  json s = json::parse(test::ReadText(out + "/summary.json"));
  const json& m = s["bodies"]["uav"]["metrics"];
  const double pos_rms = m["position_m"]["3d"]["rms"];
  const double att_rms_deg = double(m["attitude_rad"]["angle"]["rms"]) * 180.0 / M_PI;
  RecordProperty("position_rms_m", std::to_string(pos_rms));
  RecordProperty("attitude_rms_deg", std::to_string(att_rms_deg));
  EXPECT_GT(int(m["samples"]), 590);
  EXPECT_LT(pos_rms, 0.1);
  EXPECT_LT(att_rms_deg, 1.0);
  EXPECT_EQ(int(s["bodies"]["uav"]["states"]), 601);
  EXPECT_EQ(int(s["factors"]["position"]["factors"]), 601);
  EXPECT_EQ(int(s["factors"]["uav.motion"]["factors"]), 2 * 600);  // IMU + bias random walk per interval
  // The whitened residuals are consistent with the noise: chi2/dof near 1.
  EXPECT_NEAR(double(s["factors"]["position"]["chi2_per_dof"]), 1.0, 0.25);

  // Biases at the last state within 3 sigma of truth.
  auto states = ReadCsv(out + "/states_uav.csv");
  auto truth_bias = ReadCsv(dir_->File("data/truth_bias.csv"));
  ASSERT_FALSE(states.empty());
  const auto& last = states.back();
  ASSERT_EQ(last.size(), 32u) << "expected sigma columns";
  const std::vector<double>* tb = nullptr;
  for (const auto& r : truth_bias)
    if (std::abs(r[0] - last[0]) < 1e-6) tb = &r;
  ASSERT_TRUE(tb);
  for (int i = 0; i < 6; ++i) {
    const double est = last[11 + i], truth = (*tb)[1 + i], sigma = last[17 + 9 + i];
    EXPECT_GT(sigma, 0.0);
    EXPECT_LT(std::abs(est - truth), 3 * sigma) << "bias component " << i << ": est " << est << " truth " << truth
                                                << " sigma " << sigma;
  }
}

TEST_F(Figure8, WritesTumTrajectoryAndResolvedPipeline) {
  const std::string out = dir_->File("out_tum");
  auto run = test::RunCommand(std::string(KESTREL_BIN) + " run " + KESTREL_SOURCE_DIR +
                              "/examples/figure8/pipeline.yaml --set data.dir=" + dir_->File("data") +
                              " --set estimator.covariance=false --set outputs.trajectory=tum -o " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::istringstream tum(test::ReadText(out + "/trajectory_uav.tum"));
  std::string line;
  int rows = 0;
  while (std::getline(tum, line)) {
    std::istringstream ls(line);
    double v;
    int cols = 0;
    while (ls >> v) ++cols;
    ASSERT_EQ(cols, 8) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 601);
  std::string resolved = test::ReadText(out + "/pipeline.resolved.yaml");
  EXPECT_NE(resolved.find("covariance: false"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find(dir_->File("data")), std::string::npos);
  EXPECT_NE(run.output.find(out), std::string::npos) << "prints where the outputs went";
}

// A plugin built by the test (not known to the engine's build), loaded from
// the pipeline's plugin_paths and used: it pins every position.
TEST_F(Figure8, UsesAPluginFromThePipelinesPluginPaths) {
  test::WriteText(dir_->File("pinned.yaml"),
                  "extends: " + std::string(KESTREL_SOURCE_DIR) + "/examples/figure8/pipeline.yaml\n"
                  "name: pinned\n"
                  "plugin_paths: [" + std::string(KESTREL_TEST_PLUGIN_ROOT) + "/good]\n"
                  "data: {dir: " + dir_->File("data") + "}\n"
                  "estimator: {covariance: false}\n"
                  "factors:\n"
                  "  position: {enabled: false}\n"
                  "  pin: {plugin: test_constant_position, body: uav, position: [1, 2, 3], sigma: 0.0001}\n");
  const std::string out = dir_->File("out_pin");
  auto run = test::RunCommand(std::string(KESTREL_BIN) + " run " + dir_->File("pinned.yaml") + " -o " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  json s = json::parse(test::ReadText(out + "/summary.json"));
  EXPECT_EQ(int(s["factors"]["pin"]["factors"]), 601);
  EXPECT_EQ(s["factors"]["pin"]["plugin"], "test_constant_position");
  EXPECT_FALSE(s["factors"].contains("position"));
  std::istringstream tum(test::ReadText(out + "/trajectory_uav.tum"));
  double t, x, y, z, qx, qy, qz, qw;
  int rows = 0;
  while (tum >> t >> x >> y >> z >> qx >> qy >> qz >> qw) {
    EXPECT_NEAR(x, 1.0, 0.01);
    EXPECT_NEAR(y, 2.0, 0.01);
    EXPECT_NEAR(z, 3.0, 0.01);
    ++rows;
  }
  EXPECT_EQ(rows, 601);
}

}  // namespace
}  // namespace kestrel
