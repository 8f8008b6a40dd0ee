// Robust losses against an outlier stream: UWB ranges from four fixed anchors
// are the only position information of a figure-of-eight flight; 10 % of them
// are 2 m too long (non-line-of-sight). Without a robust loss the estimate is
// pulled away; with a heavy-tailed or redescending loss (Cauchy, Tukey) it
// stays within 20 % of the outlier-free result.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <Eigen/Core>
#include <random>
#include <sstream>

#include "kestrel/time.hpp"
#include "test_support.hpp"

namespace kestrel {
namespace {

struct Pose {
  double t;
  Eigen::Vector3d p;
};

std::vector<Pose> ReadTruth(const std::string& path) {
  std::istringstream in(test::ReadText(path));
  std::string line;
  std::getline(in, line);
  std::vector<Pose> out;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string c;
    std::vector<double> v;
    while (std::getline(ls, c, ',')) v.push_back(std::stod(c));
    out.push_back({v[0], Eigen::Vector3d(v[1], v[2], v[3])});
  }
  return out;
}

Eigen::Vector3d At(const std::vector<Pose>& truth, double t) {
  std::size_t i = 0;
  while (i + 2 < truth.size() && truth[i + 1].t <= t) ++i;
  const double a = (t - truth[i].t) / (truth[i + 1].t - truth[i].t);
  return (1 - a) * truth[i].p + a * truth[i + 1].p;
}

class RobustLoss : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir();
    auto sim = test::RunCommand(std::string(KESTREL_SIM_BIN) + " --seed 4 --duration 40 -o " + dir_->File("data"));
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    const auto truth = ReadTruth(dir_->File("data/truth.csv"));
    const Eigen::Vector3d anchors[] = {{-15, -10, 0}, {15, -10, 0.5}, {15, 10, 3}, {-15, 10, 6}};
    std::mt19937 rng(99);
    std::normal_distribution<double> noise(0.0, 0.1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (const char* set : {"clean", "outliers"}) {
      for (int k = 0; k < 4; ++k) {
        std::string csv = "t,range\n";
        for (double t = truth.front().t + 0.025; t < truth.back().t; t += 0.05) {  // 20 Hz, between states
          double z = (At(truth, t) - anchors[k]).norm() + noise(rng);
          const bool outlier = u(rng) < 0.1;
          if (std::string(set) == "outliers" && outlier) z += 2.0;
          csv += FormatSeconds(FromSeconds(t)) + "," + std::to_string(z) + "\n";
        }
        test::WriteText(dir_->File(std::string(set) + "/a" + std::to_string(k) + ".csv"), csv);
      }
      for (const char* f : {"imu.csv", "truth.csv"})
        test::WriteText(dir_->File(std::string(set) + "/" + f), test::ReadText(dir_->File(std::string("data/") + f)));
    }
    std::string yaml = "extends: " + std::string(KESTREL_SOURCE_DIR) + "/examples/figure8/pipeline.yaml\n"
                       "name: anchors\n"
                       "data:\n  topics:\n    /uav/position: ~\n";
    for (int k = 0; k < 4; ++k)
      yaml += "    /uwb/a" + std::to_string(k) + ": {file: a" + std::to_string(k) + ".csv, type: range}\n";
    yaml += "estimator: {covariance: false}\nfactors:\n  position: ~\n";
    for (int k = 0; k < 4; ++k) {
      const auto& a = anchors[k];
      yaml += "  uwb" + std::to_string(k) + ": {plugin: uwb_range, body: uav, topic: /uwb/a" + std::to_string(k) +
              ", sigma: 0.1, anchor: [" + std::to_string(a.x()) + ", " + std::to_string(a.y()) + ", " +
              std::to_string(a.z()) + "]}\n";
    }
    test::WriteText(dir_->File("anchors.yaml"), yaml);
  }
  static void TearDownTestSuite() { delete dir_; }

  static double Rms(const std::string& name, const std::string& data, const std::string& loss) {
    std::string overrides;
    if (!loss.empty())
      for (int k = 0; k < 4; ++k) overrides += " --set factors.uwb" + std::to_string(k) + ".robust=" + loss;
    const std::string out = dir_->File("out_" + name);
    auto r = test::RunCommand(std::string(KESTREL_BIN) + " run " + dir_->File("anchors.yaml") + " -q --set data.dir=" +
                              dir_->File(data) + overrides + " -o " + out);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    auto s = nlohmann::json::parse(test::ReadText(out + "/summary.json"));
    return s["bodies"]["uav"]["metrics"]["position_m"]["3d"]["rms"];
  }
  static test::TempDir* dir_;
};
test::TempDir* RobustLoss::dir_ = nullptr;

TEST_F(RobustLoss, KeepsTenPercentNonLineOfSightOutliersHarmless) {
  const double clean = Rms("clean", "clean", "");
  const double plain = Rms("plain", "outliers", "");
  const double huber = Rms("huber", "outliers", "'{loss: huber, scale: 2}'");
  const double cauchy = Rms("cauchy", "outliers", "'{loss: cauchy, scale: 1}'");
  const double tukey = Rms("tukey", "outliers", "'{loss: tukey, scale: 4}'");
  RecordProperty("clean_rms_m", std::to_string(clean));
  RecordProperty("plain_rms_m", std::to_string(plain));
  RecordProperty("huber_rms_m", std::to_string(huber));
  RecordProperty("cauchy_rms_m", std::to_string(cauchy));
  RecordProperty("tukey_rms_m", std::to_string(tukey));
  EXPECT_GT(plain, 1.2 * clean) << "clean " << clean << " plain " << plain;
  // Huber bounds an outlier's influence but does not remove it: ten percent of
  // one-sided 20-sigma errors still bias it (measured: ~2.8x clean), though
  // far less than no loss at all (~26x). Redescending losses reject them.
  EXPECT_LT(huber, 0.25 * plain) << "plain " << plain << " huber " << huber;
  EXPECT_LT(cauchy, 1.2 * clean) << "clean " << clean << " cauchy " << cauchy;
  EXPECT_LT(tukey, 1.2 * clean) << "clean " << clean << " tukey " << tukey;
}

}  // namespace
}  // namespace kestrel
