// Derived streams (streams:) through the engine, on the figure-of-eight.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace kestrel {
namespace {

class Streams : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir();
    auto sim = test::RunCommand(std::string(KESTREL_SIM_BIN) + " --seed 3 --duration 60 -o " + dir_->File("data"));
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
  }
  static void TearDownTestSuite() { delete dir_; }
  test::CommandResult Run(const std::string& extra, const std::string& out) {
    return test::RunCommand(std::string(KESTREL_BIN) + " run " + KESTREL_SOURCE_DIR + "/examples/figure8/pipeline.yaml" +
                            " --set data.dir=" + dir_->File("data") + " " + extra + " -o " + dir_->File(out));
  }
  static test::TempDir* dir_;
};
test::TempDir* Streams::dir_ = nullptr;

const char* kChain =
    "--set streams.fix_1hz.plugin=decimate --set streams.fix_1hz.input=/uav/position --set streams.fix_1hz.rate_hz=1 "
    "--set streams.fix_gap.plugin=outage --set streams.fix_gap.input=fix_1hz --set streams.fix_gap.from_s=20 "
    "--set streams.fix_gap.to_s=28 --set factors.position.topic=fix_gap";

TEST_F(Streams, AChainDecimatesCutsAndCountsWhatItDrops) {
  auto r = Run(kChain, "chain");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto s = nlohmann::json::parse(test::ReadText(dir_->File("chain/summary.json")));
  EXPECT_EQ(s["streams"]["fix_1hz"]["measurements"], 601);
  EXPECT_EQ(s["streams"]["fix_1hz"]["emitted"], 61);
  EXPECT_EQ(s["streams"]["fix_1hz"]["dropped"]["decimated"], 540);
  EXPECT_EQ(s["streams"]["fix_gap"]["input"], "fix_1hz");
  EXPECT_EQ(s["streams"]["fix_gap"]["dropped"]["in the outage"], 8);
  EXPECT_EQ(s["factors"]["position"]["factors"], 53);
  EXPECT_EQ(s["factors"]["position"]["measurements"], 53);
  EXPECT_EQ(s["measurements"], 12001 + 601 + 6001);  // the source's (IMU, fixes, truth): derived ones are not counted again
  // The estimate gets worse in the outage but the run stays healthy.
  EXPECT_EQ(s["health"]["status"], "ok") << s["health"].dump();
}

TEST_F(Streams, AnIdentityStreamChangesNothing) {
  auto a = Run("", "plain");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  auto b = Run("--set streams.same.plugin=scale --set streams.same.input=/uav/position --set factors.position.topic=same",
               "identity");
  ASSERT_EQ(b.exit_code, 0) << b.output;
  EXPECT_EQ(test::ReadText(dir_->File("plain/trajectory_uav.tum")), test::ReadText(dir_->File("identity/trajectory_uav.tum")));
}

TEST_F(Streams, BadStreamsAreClearErrors) {
  auto r = Run("--set streams.a.plugin=decimate --set streams.a.input=/uav/positon --set streams.a.rate_hz=1", "e1");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("streams.a.input: no topic '/uav/positon' (a source topic, or a stream declared above this one)"),
            std::string::npos) << r.output;
  r = Run("--set streams./uav/imu.plugin=decimate --set streams./uav/imu.input=/uav/position --set streams./uav/imu.every=2",
          "e2");
  EXPECT_NE(r.output.find("the data source already has a topic '/uav/imu'"), std::string::npos) << r.output;
  r = Run("--set streams.zv.plugin=stationary_detector --set streams.zv.input=/uav/position", "e3");
  EXPECT_NE(r.output.find("streams.zv.input: topic '/uav/position' carries position measurements; plugin "
                          "'stationary_detector' accepts imu"), std::string::npos) << r.output;
  r = Run("--set streams.b.plugin=outage --set streams.b.input=c --set streams.b.from_s=1 --set streams.b.to_s=2 "
          "--set streams.c.plugin=decimate --set streams.c.input=/uav/position --set streams.c.every=2",
          "e4");  // c is declared after b
  EXPECT_NE(r.output.find("streams.b.input: no topic 'c'"), std::string::npos) << r.output;
  r = Run("--set streams.zv.plugin=stationary_detector --set streams.zv.input=/uav/imu --set factors.position.topic=zv", "e5");
  EXPECT_NE(r.output.find("topic 'zv' carries flag measurements; plugin 'position_prior' accepts position, pose"),
            std::string::npos) << r.output;
}

// A flag stream's agreement with a reference flag topic (streams.X.reference): against an
// identical detector every flag agrees; against a stricter one (a lower threshold flags
// less) the stricter's flags are a subset, so precision is 1 and recall below 1.
TEST_F(Streams, AFlagStreamIsComparedWithItsReference) {
  const std::string zv = "--set streams.zv.plugin=stationary_detector --set streams.zv.input=/uav/imu "
                         "--set streams.zv.threshold=1e5 ";
  auto r = Run(zv + "--set streams.same.plugin=stationary_detector --set streams.same.input=/uav/imu "
                    "--set streams.same.threshold=1e5 --set streams.same.reference=zv "
                    "--set streams.strict.plugin=stationary_detector --set streams.strict.input=/uav/imu "
                    "--set streams.strict.threshold=2e4 --set streams.strict.reference=zv", "ref");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto s = nlohmann::json::parse(test::ReadText(dir_->File("ref/summary.json")));
  const auto& same = s["streams"]["same"]["reference"];
  EXPECT_EQ(same["topic"], "zv");
  EXPECT_EQ(same["compared"], s["streams"]["same"]["emitted"]);
  EXPECT_EQ(same["false_positive"], 0);
  EXPECT_EQ(same["false_negative"], 0);
  const auto& strict = s["streams"]["strict"]["reference"];
  const long reference_still = strict["true_positive"].get<long>() + strict["false_negative"].get<long>();
  ASSERT_GT(reference_still, 100) << "the figure-of-eight has no still IMU windows at this threshold";
  EXPECT_EQ(strict["false_positive"], 0);
  EXPECT_EQ(strict["precision"], 1.0);
  EXPECT_LT(strict["recall"].get<double>(), 1.0);
  EXPECT_EQ(strict["compared"], s["streams"]["strict"]["emitted"]);
}

TEST_F(Streams, ABadReferenceIsAClearError) {
  const std::string zv = "--set streams.zv.plugin=stationary_detector --set streams.zv.input=/uav/imu ";
  auto r = Run(zv + "--set streams.zv.reference=/uav/position", "r1");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("streams.zv.reference: topic '/uav/position' carries position measurements; a reference is a "
                          "flag topic"), std::string::npos) << r.output;
  r = Run(zv + "--set streams.zv.reference=labels", "r2");
  EXPECT_NE(r.output.find("streams.zv.reference: no topic 'labels' (a source topic, or a stream declared above this one)"),
            std::string::npos) << r.output;
  r = Run("--set streams.d.plugin=decimate --set streams.d.input=/uav/position --set streams.d.every=2 " + zv +
          "--set streams.d.reference=zv", "r3");
  EXPECT_NE(r.output.find("streams.d.reference: the stream emits position measurements; only a flag stream has a "
                          "reference"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace kestrel
