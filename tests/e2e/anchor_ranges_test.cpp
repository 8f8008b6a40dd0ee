// UWB ranges from four fixed anchors are the only position information of a
// figure-of-eight flight.
// - Robust losses against an outlier stream: 10 % of the ranges are 2 m too
//   long (non-line-of-sight). Without a robust loss the estimate is pulled
//   away; with a heavy-tailed or redescending loss (Cauchy, Tukey) it stays
//   within 20 % of the outlier-free result.
// - One file, several anchors (issue 10): the same ranges in one CSV with an
//   anchor id column give the same trajectory read as one topic with an
//   anchors table (one factor instance, one sigma), as four topics selected by
//   id from that file, and as four files.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <Eigen/Geometry>
#include <map>
#include <random>
#include <sstream>

#include "kestrel/time.hpp"
#include "test_support.hpp"

namespace kestrel {
namespace {

struct Pose {
  double t;
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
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
    out.push_back({v[0], Eigen::Vector3d(v[1], v[2], v[3]), Eigen::Quaterniond(v[7], v[4], v[5], v[6])});
  }
  return out;
}

/// The true position at t of the point at `lever` in the body frame (interpolated pose).
Eigen::Vector3d At(const std::vector<Pose>& truth, double t, const Eigen::Vector3d& lever = Eigen::Vector3d::Zero()) {
  std::size_t i = 0;
  while (i + 2 < truth.size() && truth[i + 1].t <= t) ++i;
  const double a = (t - truth[i].t) / (truth[i + 1].t - truth[i].t);
  return (1 - a) * truth[i].p + a * truth[i + 1].p + truth[i].q.slerp(a, truth[i + 1].q) * lever;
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
    for (const char* set : {"clean", "outliers", "biased", "antenna"}) {
      std::map<std::string, std::string> rows;  // stamp text -> the rows of the combined file
      for (int k = 0; k < 4; ++k) {
        std::string csv = "t,range\n";
        for (double t = truth.front().t + 0.025; t < truth.back().t; t += 0.05) {  // 20 Hz, between states
          const bool antenna = std::string(set) == "antenna";
          double z = (At(truth, t, antenna ? kAntenna : Eigen::Vector3d(Eigen::Vector3d::Zero())) - anchors[k]).norm() + noise(rng);
          const bool outlier = u(rng) < 0.1;
          if (std::string(set) == "outliers" && outlier) z += 2.0;
          if (std::string(set) == "biased") z += kBias[k];
          const std::string stamp = FormatSeconds(FromSeconds(t));
          csv += stamp + "," + std::to_string(z) + "\n";
          // The combined file: every stamp has the four anchors' rows, in an order that changes.
          std::string row = stamp + ",A" + std::to_string(k) + "," + std::to_string(z) + "\n";
          rows[stamp] = (rows[stamp].size() / 2 % 2) ? row + rows[stamp] : rows[stamp] + row;
        }
        test::WriteText(dir_->File(std::string(set) + "/a" + std::to_string(k) + ".csv"), csv);
      }
      std::string all = "t,anchor,range\n";
      for (const auto& [stamp, r] : rows) all += r;  // map order = time order (equal-width stamps)
      test::WriteText(dir_->File(std::string(set) + "/uwb.csv"), all);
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
    // Four topics from the one file, selected by id; the same four instances.
    std::string by_id = yaml;
    for (int k = 0; k < 4; ++k) {
      const std::string a = "a" + std::to_string(k);
      const std::string from = "{file: " + a + ".csv, type: range}";
      by_id.replace(by_id.find(from), from.size(),
                    "{file: uwb.csv, type: range, id_column: anchor, ids: [A" + std::to_string(k) + "]}");
    }
    test::WriteText(dir_->File("anchors_by_id.yaml"), by_id);
    // One topic, one instance, an anchors table.
    std::string table = "extends: " + std::string(KESTREL_SOURCE_DIR) + "/examples/figure8/pipeline.yaml\n"
                        "name: anchors_table\n"
                        "data:\n  topics:\n    /uav/position: ~\n"
                        "    /uwb: {file: uwb.csv, type: range, id_column: anchor}\n"
                        "estimator: {covariance: false}\nfactors:\n  position: ~\n"
                        "  uwb: {plugin: uwb_range, body: uav, topic: /uwb, sigma: 0.1, anchors: {";
    for (int k = 0; k < 4; ++k) {
      const auto& a = anchors[k];
      table += std::string(k ? ", " : "") + "A" + std::to_string(k) + ": {position: [" + std::to_string(a.x()) + ", " +
               std::to_string(a.y()) + ", " + std::to_string(a.z()) + "]}";
    }
    table += "}}\n";
    test::WriteText(dir_->File("anchors_table.yaml"), table);
    // The same with a range bias per anchor, estimated (variables:).
    std::string biased = table;
    biased.replace(biased.find("name: anchors_table\n"), std::string("name: anchors_table\n").size(),
                   "name: anchors_bias\nvariables:\n");
    for (int k = 0; k < 4; ++k) {
      const std::string v = "bias_a" + std::to_string(k);
      biased.insert(biased.find("data:\n"), "  " + v + ": {type: vector, dim: 1, prior: {sigma: 1.0}}\n");
      const std::string key = "A" + std::to_string(k) + ": {position: [";
      const std::size_t at = biased.find("]}", biased.find(key));
      biased.insert(at + 1, ", bias: " + v);
    }
    biased.replace(biased.find("estimator: {covariance: false}"), std::string("estimator: {covariance: false}").size(),
                   "estimator: {covariance: true}");  // the variables' sigmas
    test::WriteText(dir_->File("anchors_bias.yaml"), biased);
    // The antenna's lever arm as a variable (set "antenna").
    std::string lever = table;
    lever.replace(lever.find("name: anchors_table\n"), std::string("name: anchors_table\n").size(),
                  "name: anchors_lever\nvariables:\n  antenna: {type: vector, dim: 3, prior: {sigma: 1.0}}\n");
    lever.replace(lever.find("estimator: {covariance: false}"), std::string("estimator: {covariance: false}").size(),
                  "estimator: {covariance: true}");
    lever.replace(lever.find("sigma: 0.1, anchors:"), std::string("sigma: 0.1, anchors:").size(),
                  "sigma: 0.1, antenna_a_from: antenna, anchors:");
    test::WriteText(dir_->File("anchors_lever.yaml"), lever);
  }
  static constexpr double kBias[4] = {0.3, -0.2, 0.1, 0.4};  ///< m, per anchor (set "biased")
  static const Eigen::Vector3d kAntenna;                     ///< m, UAV frame (set "antenna")
  static void TearDownTestSuite() { delete dir_; }

  /// Positions of a run's trajectory_uav.tum, by stamp text.
  static std::map<std::string, Eigen::Vector3d> Track(const std::string& out) {
    std::istringstream in(test::ReadText(out + "/trajectory_uav.tum"));
    std::map<std::string, Eigen::Vector3d> track;
    std::string t;
    double x, y, z, q[4];
    while (in >> t >> x >> y >> z >> q[0] >> q[1] >> q[2] >> q[3]) track[t] = Eigen::Vector3d(x, y, z);
    return track;
  }

  static double Rms(const std::string& name, const std::string& data, const std::string& loss,
                    const std::string& pipeline = "anchors.yaml") {
    std::string overrides;
    if (!loss.empty())
      for (int k = 0; k < 4; ++k) overrides += " --set factors.uwb" + std::to_string(k) + ".robust=" + loss;
    const std::string out = dir_->File("out_" + name);
    auto r = test::RunCommand(std::string(KESTREL_BIN) + " run " + dir_->File(pipeline) + " -q --set data.dir=" +
                              dir_->File(data) + overrides + " -o " + out);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    auto s = nlohmann::json::parse(test::ReadText(out + "/summary.json"));
    return s["bodies"]["uav"]["metrics"]["position_m"]["3d"]["rms"];
  }
  static test::TempDir* dir_;
};
test::TempDir* RobustLoss::dir_ = nullptr;
constexpr double RobustLoss::kBias[4];
const Eigen::Vector3d RobustLoss::kAntenna(0.3, -0.2, 0.5);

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

TEST_F(RobustLoss, AnchorTableOnOneFileEqualsOneInstancePerAnchor) {
  const double files = Rms("files", "clean", "");
  const double by_id = Rms("by_id", "clean", "", "anchors_by_id.yaml");
  const double table = Rms("table", "clean", "", "anchors_table.yaml");
  RecordProperty("four_files_rms_m", std::to_string(files));
  RecordProperty("anchor_table_rms_m", std::to_string(table));
  EXPECT_LT(files, 0.5);  // the ranges do locate the flight
  const auto a = Track(dir_->File("out_files")), b = Track(dir_->File("out_by_id")), c = Track(dir_->File("out_table"));
  ASSERT_GT(a.size(), 100u);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  double db = 0, dc = 0;
  for (const auto& [t, p] : a) {
    ASSERT_TRUE(b.count(t) && c.count(t)) << t;
    db = std::max(db, (b.at(t) - p).norm());
    dc = std::max(dc, (c.at(t) - p).norm());
  }
  // The same residuals; only their order in the graph differs.
  EXPECT_LT(db, 1e-6) << "four topics selected by id from one file";
  EXPECT_LT(dc, 1e-6) << "one topic with an anchors table";
  EXPECT_NEAR(table, files, 1e-6);
  // One instance holds what the four held.
  auto st = nlohmann::json::parse(test::ReadText(dir_->File("out_table/summary.json")));
  auto sf = nlohmann::json::parse(test::ReadText(dir_->File("out_files/summary.json")));
  int four = 0;
  for (int k = 0; k < 4; ++k) four += sf["factors"]["uwb" + std::to_string(k)]["factors"].get<int>();
  EXPECT_GT(four, 2000);
  EXPECT_EQ(st["factors"]["uwb"]["factors"].get<int>(), four);
  EXPECT_EQ(st["factors"]["uwb"]["measurements"].get<int>(), four);
}

TEST_F(RobustLoss, AnchorIdsThatDoNotMatchAreErrorsNamingTheLine) {
  const std::string run = std::string(KESTREL_BIN) + " run " + dir_->File("anchors_table.yaml") +
                          " -q --set data.dir=" + dir_->File("clean");
  // An id the table does not have: the run stops at its row.
  auto r = test::RunCommand(run + " --set factors.uwb.anchors.A2=~ -o " + dir_->File("out_missing"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("uwb.csv:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("anchor id A2 is not in the anchors table (A0, A1, A3)"), std::string::npos) << r.output;
  // No id column: the table cannot know the anchor (one anchor's file, which has none).
  r = test::RunCommand(run + " --set data.topics./uwb.id_column=~ --set data.topics./uwb.file=a0.csv -o " +
                       dir_->File("out_noid"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("the range has no anchor id"), std::string::npos) << r.output;
  // A selected id that never occurs names the ids there are.
  r = test::RunCommand(std::string(KESTREL_BIN) + " run " + dir_->File("anchors_by_id.yaml") + " -q --set data.dir=" +
                       dir_->File("clean") + " --set 'data.topics./uwb/a3.ids=[B3]' -o " + dir_->File("out_noids"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("uwb.csv:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no rows of the id(s) this topic keeps (ids: [B3]) in column anchor; the ids in the file: A"),
            std::string::npos)
      << r.output;
}

// Issue 11: a constant range bias per anchor, as variables. Ignored, it pulls the track away;
// estimated, each bias is recovered within 3 sigma and the track is as good as without bias.
TEST_F(RobustLoss, RangeBiasesAreEstimatedAsVariables) {
  const double clean = Rms("tclean", "clean", "", "anchors_table.yaml");
  const double ignored = Rms("ignored", "biased", "", "anchors_table.yaml");
  const double estimated = Rms("estimated", "biased", "", "anchors_bias.yaml");
  RecordProperty("clean_rms_m", std::to_string(clean));
  RecordProperty("bias_ignored_rms_m", std::to_string(ignored));
  RecordProperty("bias_estimated_rms_m", std::to_string(estimated));
  EXPECT_GT(ignored, 1.5 * clean);
  EXPECT_LT(estimated, 1.2 * clean + 0.01);
  auto s = nlohmann::json::parse(test::ReadText(dir_->File("out_estimated/summary.json")));
  for (int k = 0; k < 4; ++k) {
    const auto& v = s["variables"]["bias_a" + std::to_string(k)];
    ASSERT_TRUE(v["sigma"].is_array()) << v.dump();
    const double value = v["value"][0], sigma = v["sigma"][0];
    EXPECT_GT(sigma, 0.0);
    EXPECT_LT(sigma, 0.1);
    EXPECT_LT(std::abs(value - kBias[k]), 3 * sigma) << "bias_a" << k << ": " << value << " +- " << sigma;
  }
  // variables.csv: one row per component.
  const std::string csv = test::ReadText(dir_->File("out_estimated/variables.csv"));
  EXPECT_EQ(csv.rfind("name,kind,component,value,sigma,initial\nbias_a0,vector,0,", 0), 0u) << csv;
  // The fixed-lag estimator keeps them in every window: close to the batch's values.
  const std::string out = dir_->File("out_estimated_fl");
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " run " + dir_->File("anchors_bias.yaml") + " -q --set data.dir=" +
                            dir_->File("biased") + " --set estimator.type=fixed_lag --set estimator.window_s=3 -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto f = nlohmann::json::parse(test::ReadText(out + "/summary.json"));
  // The variables' priors stand for the whole run without holding the graph's memory:
  // factors still retire as the window moves.
  const long peak = f["estimator"]["graph"]["peak_factors"], total = f["total_factors"];
  RecordProperty("fixed_lag_peak_factors", std::to_string(peak));
  EXPECT_LT(peak, total / 4) << "peak " << peak << " of " << total;
  // Their 1-sigma is the last update's marginal, given every range: the batch's, nearly.
  for (int k = 0; k < 4; ++k) {
    const auto& v = f["variables"]["bias_a" + std::to_string(k)];
    const double value = v["value"][0];
    EXPECT_NEAR(value, kBias[k], 0.1) << "fixed-lag bias_a" << k;
    ASSERT_TRUE(v["sigma"].is_array()) << v.dump();
    const double sigma = v["sigma"][0], batch = s["variables"]["bias_a" + std::to_string(k)]["sigma"][0];
    RecordProperty("fixed_lag_sigma_a" + std::to_string(k), std::to_string(sigma) + " (batch " + std::to_string(batch) + ")");
    EXPECT_GT(sigma, 0.5 * batch) << "bias_a" << k;
    EXPECT_LT(sigma, 2.0 * batch) << "bias_a" << k;
    EXPECT_LT(std::abs(value - kBias[k]), 3 * sigma) << "fixed-lag bias_a" << k << ": " << value << " +- " << sigma;
  }
}

// Issue 11: the UAV's antenna 0.6 m from its origin, its mounting unknown. Ignored, the track
// is the antenna's; estimated (antenna_a_from:), the lever arm is recovered within 3 sigma as
// the UAV turns, and the track is the body's.
TEST_F(RobustLoss, AnAntennaLeverArmIsEstimatedAsAVariable) {
  const double clean = Rms("lclean", "clean", "", "anchors_table.yaml");
  const double ignored = Rms("lever_ignored", "antenna", "", "anchors_table.yaml");
  const double estimated = Rms("lever_estimated", "antenna", "", "anchors_lever.yaml");
  RecordProperty("clean_rms_m", std::to_string(clean));
  RecordProperty("lever_ignored_rms_m", std::to_string(ignored));
  RecordProperty("lever_estimated_rms_m", std::to_string(estimated));
  EXPECT_GT(ignored, 2 * clean);
  EXPECT_LT(estimated, 0.5 * ignored);
  auto s = nlohmann::json::parse(test::ReadText(dir_->File("out_lever_estimated/summary.json")));
  const auto& v = s["variables"]["antenna"];
  ASSERT_TRUE(v["sigma"].is_array()) << v.dump();
  for (int k = 0; k < 3; ++k) {
    const double value = v["value"][k], sigma = v["sigma"][k];
    RecordProperty("antenna_" + std::to_string(k), std::to_string(value) + " +- " + std::to_string(sigma));
    EXPECT_GT(sigma, 0.0);
    EXPECT_LT(sigma, 0.1);
    EXPECT_LT(std::abs(value - kAntenna[k]), 3 * sigma) << "axis " << k << ": " << value << " +- " << sigma;
  }
  // A constant antenna beside the variable is refused at the key.
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " validate " + dir_->File("anchors_lever.yaml") +
                            " --set data.dir=" + dir_->File("antenna") + " --set 'factors.uwb.antenna_a=[0, 0, 0.1]'");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("factors.uwb.antenna_a_from: the antenna's lever arm is the variable's: give no antenna_a "
                          "as well"), std::string::npos) << r.output;
}

TEST_F(RobustLoss, BadVariablesAreClearErrorsAllAtOnce) {
  const std::string good = test::ReadText(dir_->File("anchors_bias.yaml"));
  auto validate = [&](std::string yaml, const std::vector<std::pair<std::string, std::string>>& edits) {
    for (const auto& [from, to] : edits) {
      const std::size_t at = yaml.find(from);
      EXPECT_NE(at, std::string::npos) << from;
      if (at != std::string::npos) yaml.replace(at, from.size(), to);
    }
    test::WriteText(dir_->File("bad_variables.yaml"), yaml);
    return test::RunCommand(std::string(KESTREL_BIN) + " validate " + dir_->File("bad_variables.yaml") +
                            " --set data.dir=" + dir_->File("biased"));
  };
  // The section itself: a negative sigma, a quaternion that is not unit, a missing dim.
  auto r = validate(good, {{"bias_a0: {type: vector, dim: 1, prior: {sigma: 1.0}}", "bias_a0: {type: vector, dim: 1, "
                            "prior: {sigma: -1}}\n  rot: {type: rotation, initial_quaternion: [0, 0, 0, 2]}\n  "
                            "off: {type: vector}"}});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("bad_variables.yaml:4:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("variables.bias_a0.prior.sigma: expected a number > 0, found -1"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("variables.rot.initial_quaternion: not a unit quaternion (norm 2"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("variables.off.dim: type vector needs its dimension (dim: 1..3)"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("3 configuration errors"), std::string::npos) << r.output;
  // Factors naming them: a variable that does not exist, one of the wrong dimension (an
  // instance stops at its first error; other instances are checked as well).
  r = validate(good, {{"bias: bias_a1", "bias: bias_a9"}});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("bad_variables.yaml:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("factors.uwb.anchors.A1.bias: no variable named 'bias_a9' (did you mean 'bias_a0'?); "
                          "declared under variables: bias_a0, bias_a1, bias_a2, bias_a3"),
            std::string::npos) << r.output;
  r = validate(good, {{"bias_a2: {type: vector, dim: 1", "bias_a2: {type: vector, dim: 3"}});
  EXPECT_NE(r.output.find("factors.uwb.anchors.A2.bias: variable 'bias_a2' is a vector of dim 3; this parameter takes "
                          "a vector of dim 1"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace kestrel
