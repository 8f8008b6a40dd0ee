// One run per output folder, and a folder whose files belong together
// (io/output_lock.hpp, run_command.cpp): a second run into a folder in use is
// refused; a run killed on its way leaves the earlier complete run's
// pipeline.resolved.yaml beside that run's results; temporary files that killed
// writers left behind are removed by the next run.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "test_support.hpp"

namespace kestrel {
namespace {

namespace fs = std::filesystem;

class OutputFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    auto s = test::RunCommand(std::string(KESTREL_SIM_BIN) + " --duration 20 -o " + dir_.File("data"));
    ASSERT_EQ(s.exit_code, 0) << s.output;
  }
  std::string RunCmd(const std::string& out, const std::string& extra = "") {
    return std::string(KESTREL_BIN) + " run " + KESTREL_SOURCE_DIR + "/examples/figure8/pipeline.yaml -q --set data.dir=" +
           dir_.File("data") + " " + extra + " -o " + out;
  }
  test::TempDir dir_;
};

TEST_F(OutputFolder, ASecondRunIntoAFolderInUseIsRefused) {
  const std::string out = dir_.File("out");
  fs::create_directories(out);
  // flock(1) holds the folder's lock (the same kind of lock a running kestrel
  // holds) while kestrel runs inside it: kestrel refuses at once.
  auto refused = test::RunCommand("flock " + out + "/.kestrel.lock -c '" + RunCmd(out) + "; echo EXIT $?'");
  EXPECT_NE(refused.output.find(out + ": the output folder is in use by another kestrel run"), std::string::npos)
      << refused.output;
  EXPECT_NE(refused.output.find("EXIT 1"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(out + "/summary.json")) << "a refused run wrote outputs";
  // Free, it runs; and the lock does not outlive the run.
  auto r = test::RunCommand(RunCmd(out) + " && flock -n " + out + "/.kestrel.lock true && echo FREE");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("FREE"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out + "/summary.json"));
}

TEST_F(OutputFolder, AKilledRunLeavesTheEarlierRunsResolvedPipeline) {
  const std::string out = dir_.File("out");
  auto first = test::RunCommand(RunCmd(out, "--set name=first_run"));
  ASSERT_EQ(first.exit_code, 0) << first.output;
  ASSERT_NE(test::ReadText(out + "/pipeline.resolved.yaml").find("first_run"), std::string::npos);
  // A second run, SIGKILLed as soon as its pending resolved pipeline exists.
  test::RunCommand("bash -c '" + RunCmd(out, "--set name=second_run") + " & pid=$!; for i in $(seq 2000); do [ -e " +
                   out + "/pipeline.resolved.yaml.pending ] && break; sleep 0.005; done; kill -9 $pid; wait'");
  EXPECT_NE(test::ReadText(out + "/pipeline.resolved.yaml").find("first_run"), std::string::npos)
      << "the killed run's pipeline replaced the complete run's";
  EXPECT_TRUE(fs::exists(out + "/pipeline.resolved.yaml.pending"));
  // The next complete run replaces both.
  auto third = test::RunCommand(RunCmd(out, "--set name=third_run"));
  ASSERT_EQ(third.exit_code, 0) << third.output;
  EXPECT_NE(test::ReadText(out + "/pipeline.resolved.yaml").find("third_run"), std::string::npos);
  EXPECT_FALSE(fs::exists(out + "/pipeline.resolved.yaml.pending"));
}

TEST_F(OutputFolder, TemporariesOfDeadWritersAreRemoved) {
  const std::string out = dir_.File("out");
  fs::create_directories(out);
  // A pid that surely has no process: one that has just exited.
  auto dead = test::RunCommand("bash -c 'true & p=$!; wait $p; echo $p'");
  std::string pid = dead.output;
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == '\r')) pid.pop_back();
  ASSERT_FALSE(pid.empty());
  test::WriteText(out + "/summary.json.tmp." + pid, "half a file");
  test::WriteText(out + "/notes.tmp.txt", "not a temporary of ours");
  auto r = test::RunCommand(RunCmd(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(out + "/summary.json.tmp." + pid));
  EXPECT_TRUE(fs::exists(out + "/notes.tmp.txt"));
}

}  // namespace
}  // namespace kestrel
