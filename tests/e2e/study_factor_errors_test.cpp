// Bad input for the study's factors: clear errors naming the pipeline
// position or the data line, and a non-zero exit.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace kestrel {
namespace {

class StudyFactorErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string imu = "t,ax,ay,az,wx,wy,wz\n";
    for (int k = 0; k <= 400; ++k) imu += std::to_string(k * 0.005) + ",0,0,9.81,0,0,0\n";
    test::WriteText(dir_.File("data/imu.csv"), imu);
    test::WriteText(dir_.File("data/ugv.csv"), "t,x,y,z\n0,0,0,0\n1,0,0,0\n");
    test::WriteText(dir_.File("data/uwb.csv"), "t,range\n0.5,2.0\n0.55,-1.0\n");
    test::WriteText(dir_.File("data/hover.csv"), "t,value\n0.5,1\n");
    test::WriteText(dir_.File("data/hover_bad.csv"), "t,value\n0.5,1\n0.6,0.5\n");
  }
  std::string Base() const {
    return "kestrel: 1\n"                                                  // 1
           "name: t\n"                                                     // 2
           "data:\n"                                                       // 3
           "  source: csv\n"                                               // 4
           "  dir: data\n"                                                 // 5
           "  topics:\n"                                                   // 6
           "    /imu: {file: imu.csv, type: imu}\n"                        // 7
           "    /ugv: {file: ugv.csv, type: position}\n"                   // 8
           "    /uwb: {file: uwb.csv, type: range}\n"                      // 9
           "    /hover: {file: hover.csv, type: flag}\n"                   // 10
           "    /hover_bad: {file: hover_bad.csv, type: flag}\n"           // 11
           "bodies:\n"                                                     // 12
           "  uav:\n"                                                      // 13
           "    motion: {plugin: imu_preintegration, topic: /imu}\n"       // 14
           "    states: {rate_hz: 10}\n"                                   // 15
           "    prior: {position: 0.1, velocity: 0.1, attitude_deg: 1}\n"  // 16
           "  ugv: {kind: position, states: {follow: uav}}\n"              // 17
           "factors:\n";                                                   // 18
  }
  test::CommandResult Run(const std::string& factors) {
    test::WriteText(dir_.File("p.yaml"), Base() + factors);
    return test::RunCommand(std::string(KESTREL_BIN) + " run " + dir_.File("p.yaml") + " -o " + dir_.File("out"));
  }
  std::string P() const { return dir_.File("p.yaml"); }
  test::TempDir dir_;
};

TEST_F(StudyFactorErrors, HoverStreamOfTheWrongType) {
  auto r = Run("  hover: {plugin: hover, body: uav, topic: /uwb, sigma: 0.01}\n");  // 19
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(P() + ":19:44: factors.hover.topic: topic '/uwb' carries range measurements; plugin 'hover' accepts flag, mode"), std::string::npos) << r.output;
}

TEST_F(StudyFactorErrors, HoverFlagThatIsNotZeroOrOne) {
  auto r = Run("  hover: {plugin: hover, body: uav, topic: /hover_bad, sigma: 0.01}\n");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(dir_.File("data/hover_bad.csv") + ":3: factor 'hover': hover flag must be 0 or 1, found 0.5"), std::string::npos) << r.output;
}

TEST_F(StudyFactorErrors, NegativeRange) {
  auto r = Run("  ugv_odom: {plugin: position_prior, body: ugv, topic: /ugv, sigma: 0.1}\n"
               "  uwb: {plugin: uwb_range, between: [uav, ugv], topic: /uwb, sigma: 0.1}\n");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(dir_.File("data/uwb.csv") + ":3: factor 'uwb': range -1.000000 m is negative"), std::string::npos) << r.output;
}

TEST_F(StudyFactorErrors, MissingUgvBody) {
  auto r = Run("  uwb: {plugin: uwb_range, between: [uav, badger], topic: /uwb, sigma: 0.1}\n");  // 19
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(P() + ":19:37: factors.uwb.between: no body named 'badger' in bodies"), std::string::npos) << r.output;
}

TEST_F(StudyFactorErrors, LeverArmOfTheWrongLength) {
  auto r = Run("  uwb: {plugin: uwb_range, between: [uav, ugv], topic: /uwb, sigma: 0.1, antenna_a: [0.1, 0.2]}\n");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(P() + ":19:85: factors.uwb.antenna_a: expected 3 numbers (m), found a list of 2"), std::string::npos) << r.output;
}

TEST_F(StudyFactorErrors, AnchorModeNeedsOneBody) {
  auto r = Run("  uwb: {plugin: uwb_range, between: [uav, ugv], topic: /uwb, sigma: 0.1, anchor: [0, 0, 0]}\n");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("factors.uwb.anchor: a fixed anchor goes with body: <name>, not between: [a, b]"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace kestrel
