// Every kind of pipeline mistake gives `file:line:column: key.path: message`
// and a non-zero exit, all errors at once, before anything runs.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>

#include "test_support.hpp"

namespace kestrel {
namespace {

class ConfigErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    test::WriteText(dir_.File("data/imu.csv"), "t,ax,ay,az,wx,wy,wz\n0,0,0,9.81,0,0,0\n0.005,0,0,9.81,0,0,0\n");
    test::WriteText(dir_.File("data/pos.csv"), "t,x,y,z\n0,0,0,0\n");
  }
  // Writes the pipeline and runs `kestrel validate`; returns the output.
  test::CommandResult Validate(const std::string& yaml, const std::string& extra = "") {
    test::WriteText(dir_.File("p.yaml"), yaml);
    return test::RunCommand(std::string(KESTREL_BIN) + " validate " + dir_.File("p.yaml") + " " + extra);
  }
  std::string P() const { return dir_.File("p.yaml"); }
  static std::string Base() {
    return "kestrel: 1\n"                                                       // 1
           "name: t\n"                                                          // 2
           "data:\n"                                                            // 3
           "  source: csv\n"                                                    // 4
           "  dir: data\n"                                                      // 5
           "  topics:\n"                                                        // 6
           "    /imu: {file: imu.csv, type: imu}\n"                             // 7
           "    /pos: {file: pos.csv, type: position}\n"                        // 8
           "bodies:\n"                                                          // 9
           "  uav:\n"                                                           // 10
           "    motion: {plugin: imu_preintegration, topic: /imu}\n"            // 11
           "    states: {rate_hz: 10}\n";                                       // 12
  }
  test::TempDir dir_;
};

TEST_F(ConfigErrors, ValidPipelinePasses) {
  auto r = Validate(Base() + "factors:\n  pos: {plugin: position_prior, body: uav, topic: /pos, sigma: 0.1}\n");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST_F(ConfigErrors, AllPluginParameterErrorsAtOnce) {
  auto r = Validate(Base() +
                    "factors:\n"                                                                    // 13
                    "  pos:\n"                                                                      // 14
                    "    plugin: position_prior\n"                                                  // 15
                    "    body: uav\n"                                                               // 16
                    "    topic: /pos\n"                                                             // 17
                    "    sigma: [0.1, -0.2, 0.2]\n"                                                 // 18
                    "    lever_arm: [0, 0]\n"                                                       // 19
                    "    sigam: 3\n");                                                              // 20
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(P() + ":18:18: factors.pos.sigma[1]: expected a number > 0, found -0.2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(P() + ":19:16: factors.pos.lever_arm: expected 3 numbers (m), found a list of 2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(P() + ":20:5: factors.pos.sigam: unknown key (did you mean 'sigma'?)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("3 configuration errors"), std::string::npos) << r.output;
}

TEST_F(ConfigErrors, MissingRequiredParameter) {
  auto r = Validate(Base() + "factors:\n  pos: {plugin: position_prior, body: uav, topic: /pos}\n");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(P() + ":14:8: factors.pos.sigma: give sigma (m), or sigma_from: message to use each message's covariance"), std::string::npos) << r.output;
}

TEST_F(ConfigErrors, UnknownPluginAndWrongRole) {
  auto r = Validate(Base() +
                    "factors:\n"
                    "  a: {plugin: position_prio, body: uav, topic: /pos, sigma: 1}\n"     // 14
                    "  b: {plugin: csv, body: uav, topic: /pos}\n");                      // 15
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(P() + ":14:15: factors.a.plugin: no factor plugin named 'position_prio' (did you mean 'position_prior'?)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(P() + ":15:15: factors.b.plugin: plugin 'csv' ("), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("is a data_source plugin, expected a factor plugin"), std::string::npos) << r.output;
}

TEST_F(ConfigErrors, TopLevelAndSectionKeys) {
  auto r = Validate(Base() + "estimater: {type: batch}\noutputs: {trajectory: [tum, kml]}\nestimator: {solver: {max_iterations: 0}}\n");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(P() + ":13:1: estimater: unknown key (did you mean 'estimator'?)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("outputs.trajectory: expected tum and/or csv, found 'kml'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(P() + ":15:38: estimator.solver.max_iterations: expected a number >= 1, found 0"), std::string::npos) << r.output;
}

TEST_F(ConfigErrors, WrongVersionAndMissingName) {
  auto r = Validate("kestrel: 2\ndata: {source: csv, topics: {}}\nbodies: {uav: {states: {rate_hz: 10}}}\n");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(P() + ":1:10: kestrel: expected DSL version 1, found '2'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(P() + ":1:1: name: expected a pipeline name"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("bodies.uav.states.rate_hz: states at a fixed rate need a motion model"), std::string::npos) << r.output;
}

TEST_F(ConfigErrors, UnknownBodyAndTopic) {
  auto r = Validate(Base() + "factors:\n  pos: {plugin: position_prior, body: uva, topic: /pos, sigma: 1}\n");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(P() + ":14:39: factors.pos.body: no body named 'uva' (did you mean 'uav'?) in bodies"), std::string::npos) << r.output;
}

TEST_F(ConfigErrors, MissingTopicAndWrongTopicTypeAreReportedBeforeRunning) {
  test::WriteText(P(), Base() +
                           "factors:\n"
                           "  a: {plugin: position_prior, body: uav, topic: /nope, sigma: 1}\n"   // 14
                           "  b: {plugin: position_prior, body: uav, topic: /imu, sigma: 1}\n");  // 15
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " run " + P() + " -o " + dir_.File("out"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(P() + ":14:49: factors.a.topic: the data source has no topic '/nope'; its topics: /imu, /pos"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(P() + ":15:49: factors.b.topic: topic '/imu' carries imu measurements; plugin 'position_prior' accepts position, pose"), std::string::npos) << r.output;
}

TEST_F(ConfigErrors, ErrorsInABaseFileNameTheBaseFile) {
  test::WriteText(dir_.File("base.yaml"), Base() + "factors:\n  pos: {plugin: position_prior, body: uav, topic: /pos, sigma: abc}\n");
  auto r = Validate("extends: base.yaml\nname: child\n");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(dir_.File("base.yaml") + ":14:64: factors.pos.sigma: expected 3 numbers or one number (m), found 'abc'"), std::string::npos) << r.output;
}

TEST_F(ConfigErrors, OverridesAreValidatedToo) {
  auto r = Validate(Base() + "factors:\n  pos: {plugin: position_prior, body: uav, topic: /pos, sigma: 0.1}\n",
                    "--set factors.pos.sigma=-1 --set factors.pos.enabled=maybe");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("<command line: --set factors.pos.sigma=-1>: factors.pos.sigma: expected a number > 0, found -1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("<command line: --set factors.pos.enabled=maybe>: factors.pos.enabled: expected true or false"), std::string::npos) << r.output;
}

TEST_F(ConfigErrors, YamlSyntaxAndDuplicateKeys) {
  auto r = Validate(Base() + "name: again\n");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(P() + ":13:1: name: key given twice in the same mapping"), std::string::npos) << r.output;
  r = Validate("kestrel: 1\nname: [oops\n");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("invalid YAML"), std::string::npos) << r.output;
}

TEST_F(ConfigErrors, MissingPipelineFileAndPluginPath) {
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " validate " + dir_.File("none.yaml"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(dir_.File("none.yaml") + ": pipeline file not found"), std::string::npos) << r.output;
  r = Validate(Base() + "plugin_paths: [no_such_dir]\n");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(P() + ":13:16: plugin_paths: folder not found"), std::string::npos) << r.output;
}

TEST_F(ConfigErrors, BadDataIsAnErrorWithFileAndLineAndKeepsWrittenOutputs) {
  test::WriteText(dir_.File("data/pos.csv"), "t,x,y,z\n0,0,0,0\n0.1,1,inf,0\n");
  test::WriteText(P(), Base() + "factors:\n  pos: {plugin: position_prior, body: uav, topic: /pos, sigma: 1}\n");
  test::WriteText(dir_.File("out/keep.txt"), "earlier results");
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " run " + P() + " -o " + dir_.File("out"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find(dir_.File("data/pos.csv") + ":3: topic '/pos': column y: value is inf (NaN/Inf not allowed)"), std::string::npos) << r.output;
  EXPECT_EQ(test::ReadText(dir_.File("out/keep.txt")), "earlier results");
}

// Bad data files (issue 12): each is an error naming the file and line, never
// a hang, bad_alloc or a message cut short.
TEST_F(ConfigErrors, AFifoAsADataFileIsRefusedNotOpened) {
  std::filesystem::remove(dir_.File("data/pos.csv"));
  ASSERT_EQ(mkfifo(dir_.File("data/pos.csv").c_str(), 0600), 0);
  test::WriteText(P(), Base() + "factors:\n  pos: {plugin: position_prior, body: uav, topic: /pos, sigma: 1}\n");
  // (timeout: before, open() blocked forever)
  auto r = test::RunCommand("timeout 60 " + std::string(KESTREL_BIN) + " run " + P() + " -o " + dir_.File("out"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("not a regular file (a directory, FIFO or device): " + dir_.File("data/pos.csv")),
            std::string::npos) << r.output;
}

TEST_F(ConfigErrors, AnOverlongRowIsAnErrorWithItsLine) {
  test::WriteText(dir_.File("data/pos.csv"), "t,x,y,z\n0,0,0,0\n" + std::string(3u << 20, ',') + "\n");
  test::WriteText(P(), Base() + "factors:\n  pos: {plugin: position_prior, body: uav, topic: /pos, sigma: 1}\n");
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " run " + P() + " -o " + dir_.File("out"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(dir_.File("data/pos.csv") + ":3: topic '/pos': line longer than 1048576 bytes: not a CSV row"),
            std::string::npos) << r.output.substr(0, 2000);
  EXPECT_EQ(r.output.find("internal error"), std::string::npos);
}

TEST_F(ConfigErrors, ANulByteInAValueIsShownNotCutShort) {
  test::WriteText(dir_.File("data/pos.csv"), std::string("t,x,y,z\n0,0,0,0\n0.1,1,\0" "2,0\n", 27));
  test::WriteText(P(), Base() + "factors:\n  pos: {plugin: position_prior, body: uav, topic: /pos, sigma: 1}\n");
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " run " + P() + " -o " + dir_.File("out"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(dir_.File("data/pos.csv") + ":3: topic '/pos': column y: '\\x002' is not a number"),
            std::string::npos) << r.output;
}

}  // namespace
}  // namespace kestrel
