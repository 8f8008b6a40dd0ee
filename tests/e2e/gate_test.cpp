// The chi-square gate: position fixes with gross errors are rejected against
// the estimate, counted in the summary, and the solution is as good as
// without them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "test_support.hpp"

namespace kestrel {
namespace {

TEST(Gate, RejectsGrossPositionErrorsAndCountsThem) {
  test::TempDir dir;
  auto sim = test::RunCommand(std::string(KESTREL_SIM_BIN) + " --seed 11 --duration 40 -o " + dir.File("data"));
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  // Every 20th fix gets +3 m on x.
  std::istringstream in(test::ReadText(dir.File("data/position.csv")));
  std::string line, out;
  std::getline(in, line);
  out = line + "\n";
  int row = 0, outliers = 0;
  while (std::getline(in, line)) {
    if (++row % 20 == 0) {
      std::stringstream ls(line);
      std::string t, x, y, z;
      std::getline(ls, t, ',');
      std::getline(ls, x, ',');
      std::getline(ls, y, ',');
      std::getline(ls, z, ',');
      line = t + "," + std::to_string(std::stod(x) + 3.0) + "," + y + "," + z;
      ++outliers;
    }
    out += line + "\n";
  }
  test::WriteText(dir.File("bad/position.csv"), out);
  for (const char* f : {"imu.csv", "truth.csv"})
    test::WriteText(dir.File(std::string("bad/") + f), test::ReadText(dir.File(std::string("data/") + f)));

  const std::string run = std::string(KESTREL_BIN) + " run " + KESTREL_SOURCE_DIR +
                          "/examples/figure8/pipeline.yaml -q --set estimator.covariance=false";
  auto rms = [&](const std::string& o) {
    auto s = nlohmann::json::parse(test::ReadText(o + "/summary.json"));
    return double(s["bodies"]["uav"]["metrics"]["position_m"]["3d"]["rms"]);
  };
  ASSERT_EQ(test::RunCommand(run + " --set data.dir=" + dir.File("data") + " -o " + dir.File("clean")).exit_code, 0);
  ASSERT_EQ(test::RunCommand(run + " --set data.dir=" + dir.File("bad") + " -o " + dir.File("ungated")).exit_code, 0);
  auto gated = test::RunCommand(run + " --set data.dir=" + dir.File("bad") +
                                " --set factors.position.gate.chi2=0.999 -o " + dir.File("gated"));
  ASSERT_EQ(gated.exit_code, 0) << gated.output;
  auto s = nlohmann::json::parse(test::ReadText(dir.File("gated/summary.json")));
  const int rejected = s["factors"]["position"]["rejected"];
  EXPECT_GE(rejected, outliers);
  EXPECT_LE(rejected, outliers + 8);  // 0.1 % of ~400 inliers may go too
  const double clean = rms(dir.File("clean")), ungated = rms(dir.File("ungated")), with_gate = rms(dir.File("gated"));
  RecordProperty("clean_rms", std::to_string(clean));
  RecordProperty("ungated_rms", std::to_string(ungated));
  RecordProperty("gated_rms", std::to_string(with_gate));
  EXPECT_GT(ungated, 1.5 * clean);
  EXPECT_LT(with_gate, 1.2 * clean);
}

}  // namespace
}  // namespace kestrel
