// One run per output folder, and a folder whose files belong together
// (io/output_lock.hpp, io/output_stage.hpp, run_command.cpp): a second run into
// a folder in use is refused; a run killed at any moment, or failing, leaves the
// earlier complete run's files as they were; a location that cannot take a run
// is refused before it starts; temporary files that killed writers left behind
// are removed by the next run.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include "test_support.hpp"

namespace kestrel {
namespace {

namespace fs = std::filesystem;

class OutputFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    auto s = test::RunCommand(std::string(KESTREL_SIM_BIN) + " --duration 60 -o " + dir_.File("data"));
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

/// The folder's files (not the hidden book-keeping), name -> contents.
std::map<std::string, std::string> Snapshot(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename().string()[0] != '.')
      files[e.path().filename().string()] = test::ReadText(e.path().string());
  return files;
}

std::string Names(const std::map<std::string, std::string>& files) {
  std::string s;
  for (const auto& [name, text] : files) s += name + " ";
  return s;
}

// kill -9 at many moments of a run (from its start to its last writes): the
// folder always holds the earlier complete run's files, byte for byte, and
// nothing else; the next complete run replaces them all, also dropping the
// files the earlier run wrote and it does not.
TEST_F(OutputFolder, ARunKilledAtAnyMomentLeavesTheEarlierRunsOutputsIntact) {
  const std::string out = dir_.File("out");
  auto first = test::RunCommand(RunCmd(out, "--set name=first_run --set estimator.type=fixed_lag"));
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const auto before = Snapshot(out);
  ASSERT_EQ(before.size(), 6u) << Names(before);  // with the real-time trajectory and states
  ASSERT_NE(before.at("pipeline.resolved.yaml").find("first_run"), std::string::npos);
  int killed = 0;
  for (const char* wait : {"stage", "0.02", "0.1", "0.2", "0.35", "0.5", "0.7", "0.9"}) {
    const std::string until = std::string(wait) == "stage"
                                  ? "for i in $(seq 4000); do ls -d " + out + "/.kestrel-stage.* >/dev/null 2>&1 && break; "
                                    "sleep 0.001; done"
                                  : std::string("sleep ") + wait;
    auto r = test::RunCommand("bash -c '" + RunCmd(out, "--set name=second_run") + " >/dev/null 2>&1 & pid=$!; " + until +
                              "; kill -9 $pid 2>/dev/null && echo KILLED; wait'");
    if (r.output.find("KILLED") != std::string::npos) ++killed;
    const auto after = Snapshot(out);
    EXPECT_EQ(Names(after), Names(before)) << "killed after " << wait;
    for (const auto& [name, text] : before)
      EXPECT_TRUE(after.count(name) && after.at(name) == text) << name << " changed by a run killed after " << wait;
  }
  EXPECT_GE(killed, 5) << "the runs ended before they could be killed";
  // The next complete run (batch: no real-time files) replaces them all.
  auto third = test::RunCommand(RunCmd(out, "--set name=third_run"));
  ASSERT_EQ(third.exit_code, 0) << third.output;
  const auto now = Snapshot(out);
  EXPECT_EQ(Names(now), "pipeline.resolved.yaml states_uav.csv summary.json trajectory_uav.tum ");
  EXPECT_NE(now.at("pipeline.resolved.yaml").find("third_run"), std::string::npos);
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().rfind(".kestrel-stage.", 0), std::string::npos)
        << "a killed run's stage outlived the next run: " << e.path();
}

// A run that fails on its data leaves the earlier run's outputs as they were,
// and its own resolved pipeline beside them as pipeline.failed.yaml.
TEST_F(OutputFolder, AFailedRunLeavesTheEarlierRunsOutputs) {
  const std::string out = dir_.File("out");
  auto first = test::RunCommand(RunCmd(out, "--set name=first_run"));
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const auto before = Snapshot(out);
  // A row in the middle of the position fixes that is not numbers: found during the run.
  fs::copy(dir_.File("data"), dir_.File("bad"), fs::copy_options::recursive);
  std::string pos = test::ReadText(dir_.File("bad/position.csv"));
  std::size_t at = 0;
  for (int k = 0; k < 150; ++k) at = pos.find('\n', at) + 1;
  pos.insert(at, "12.3456,not,a,number\n");
  test::WriteText(dir_.File("bad/position.csv"), pos);
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " run " + KESTREL_SOURCE_DIR + "/examples/figure8/pipeline.yaml" +
                            " --set data.dir=" + dir_.File("bad") + " --set name=failed_run -o " + out);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("position.csv:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("running pipeline"), std::string::npos) << "expected a failure during the run: " << r.output;
  auto after = Snapshot(out);
  ASSERT_TRUE(after.count("pipeline.failed.yaml")) << Names(after);
  EXPECT_NE(after.at("pipeline.failed.yaml").find("failed_run"), std::string::npos);
  after.erase("pipeline.failed.yaml");
  EXPECT_EQ(after, before) << "the failed run changed the earlier run's outputs";
}

// An output location that cannot take the run is an error before any work.
TEST_F(OutputFolder, AReadOnlyOrFullLocationIsRefusedBeforeTheRun) {
  const std::string mnt = dir_.File("mnt");
  fs::create_directories(mnt);
  auto ro = test::RunCommand("mount -t tmpfs -o ro,size=1m tmpfs " + mnt + " 2>&1");
  if (ro.exit_code != 0) GTEST_SKIP() << "cannot mount a tmpfs here (needs root): " << ro.output;
  auto r = test::RunCommand(RunCmd(mnt));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(mnt + ": "), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("running pipeline"), std::string::npos) << "the run started: " << r.output;
  test::RunCommand("umount " + mnt);
  // Full: 1 MiB of which a file takes nearly all.
  ASSERT_EQ(test::RunCommand("mount -t tmpfs -o size=1m tmpfs " + mnt).exit_code, 0);
  test::RunCommand("head -c 1000000 /dev/zero > " + mnt + "/filler");
  r = test::RunCommand(RunCmd(mnt + "/out"));
  test::RunCommand("umount " + mnt);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(mnt + "/out: the output location is full"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("running pipeline"), std::string::npos) << "the run started: " << r.output;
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
