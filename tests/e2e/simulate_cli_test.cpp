// `kestrel simulate` and `kestrel experiment` with scenario.file, against a
// fake simulator: a shell script that records its arguments and creates
// OUT/.ok (docs/pipeline.md, "kestrel simulate": the simulator protocol).
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <vector>

#include "test_support.hpp"

namespace kestrel {
namespace {

namespace fs = std::filesystem;

/// A fake simulator in dir/bin/<name>: writes its arguments, one per line, to
/// dir/argv.txt and creates OUT/.ok; exits with $FAKE_EXIT (default 0), or
/// kills itself with $FAKE_SIGNAL. With `then`, runs that command line last
/// (with $seed and $out set).
std::string WriteFakeSimulator(const test::TempDir& dir, const std::string& name = "fake-sim",
                               const std::string& then = "") {
  const std::string path = dir.File("bin/" + name);
  test::WriteText(path,
                  "#!/bin/sh\n"
                  "printf '%s\\n' \"$@\" > '" + dir.File("argv.txt") + "'\n"
                  "out=; seed=1; prev=\n"
                  "for a in \"$@\"; do\n"
                  "  [ \"$prev\" = -o ] && out=$a\n"
                  "  [ \"$prev\" = --seed ] && seed=$a\n"
                  "  prev=$a\n"
                  "done\n"
                  "mkdir -p \"$out\" && touch \"$out/.ok\"\n"
                  "[ -n \"$FAKE_SIGNAL\" ] && kill -\"$FAKE_SIGNAL\" $$\n" +
                      then + "\n"
                  "exit ${FAKE_EXIT:-0}\n");
  fs::permissions(path, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec);
  return path;
}

std::vector<std::string> Lines(const std::string& path) {
  std::istringstream in(test::ReadText(path));
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::string Kestrel() { return std::string(KESTREL_BIN); }

TEST(Simulate, PassesTheScenarioOutputSeedAndSets) {
  test::TempDir dir;
  const std::string sim = WriteFakeSimulator(dir);
  test::WriteText(dir.File("s.yaml"), "kestrel_scenario: 1\nsimulator: " + sim + "\nseed: 1\nduration: 150\n");
  auto r = test::RunCommand(Kestrel() + " simulate " + dir.File("s.yaml") + " -o " + dir.File("out") +
                            " --seed 5 --set lidar.rate_hz=20 --set 'lidar.lever=[1, 2]' --csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir.File("out/.ok")));
  const std::vector<std::string> want = {dir.File("s.yaml"), "-o", dir.File("out"), "--seed", "5",
                                         "--set", "lidar.rate_hz=20", "--set", "lidar.lever=[1, 2]",
                                         "--set", "output.csv=true"};
  EXPECT_EQ(Lines(dir.File("argv.txt")), want);
}

TEST(Simulate, WithoutSeedOrSetOnlyTheScenarioAndOutput) {
  test::TempDir dir;
  const std::string sim = WriteFakeSimulator(dir);
  test::WriteText(dir.File("s.yaml"), "kestrel_scenario: 1\nsimulator: " + sim + "\n");
  auto r = test::RunCommand("cd " + dir.path() + " && " + Kestrel() + " simulate s.yaml -o data");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(Lines(dir.File("argv.txt")), (std::vector<std::string>{"s.yaml", "-o", "data"}));
  EXPECT_TRUE(fs::exists(dir.File("data/.ok")));
}

TEST(Simulate, ForwardsTheExitStatus) {
  test::TempDir dir;
  const std::string sim = WriteFakeSimulator(dir);
  test::WriteText(dir.File("s.yaml"), "kestrel_scenario: 1\nsimulator: " + sim + "\n");
  auto r = test::RunCommand("FAKE_EXIT=3 " + Kestrel() + " simulate " + dir.File("s.yaml") + " -o " + dir.File("out"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
}

TEST(Simulate, ASimulatorKilledByASignalIsAnError) {
  test::TempDir dir;
  const std::string sim = WriteFakeSimulator(dir);
  test::WriteText(dir.File("s.yaml"), "kestrel_scenario: 1\nsimulator: " + sim + "\n");
  auto r = test::RunCommand("FAKE_SIGNAL=TERM " + Kestrel() + " simulate " + dir.File("s.yaml") + " -o " + dir.File("out"));
  EXPECT_EQ(r.exit_code, 128 + 15) << r.output;
  EXPECT_NE(r.output.find("error: the simulator " + sim + " was killed by signal 15"), std::string::npos) << r.output;
}

TEST(Simulate, FindsTheSimulatorByNameOnPathOrRelativeToTheFile) {
  test::TempDir dir;
  WriteFakeSimulator(dir, "kestrel-fake-test-sim");
  test::WriteText(dir.File("s.yaml"), "kestrel_scenario: 1\nsimulator: kestrel-fake-test-sim\n");
  auto r = test::RunCommand("PATH=" + dir.File("bin") + ":$PATH " + Kestrel() + " simulate " + dir.File("s.yaml") +
                            " -o " + dir.File("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir.File("out/.ok")));
  // A path is relative to the scenario file, not to the working directory.
  test::WriteText(dir.File("scenarios/s.yaml"), "kestrel_scenario: 1\nsimulator: ../bin/kestrel-fake-test-sim\n");
  r = test::RunCommand("cd / && " + Kestrel() + " simulate " + dir.File("scenarios/s.yaml") + " -o " + dir.File("out2"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir.File("out2/.ok")));
}

TEST(Simulate, ExtendsSuppliesTheSimulator) {
  test::TempDir dir;
  const std::string sim = WriteFakeSimulator(dir);
  test::WriteText(dir.File("base.yaml"), "kestrel_scenario: 1\nsimulator: " + sim + "\nduration: 150\n");
  test::WriteText(dir.File("variants/short.yaml"), "extends: ../base.yaml\nduration: 30\n");
  auto r = test::RunCommand(Kestrel() + " simulate " + dir.File("variants/short.yaml") + " -o " + dir.File("out") +
                            " --seed 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(Lines(dir.File("argv.txt")),
            (std::vector<std::string>{dir.File("variants/short.yaml"), "-o", dir.File("out"), "--seed", "2"}));
}

TEST(Simulate, MissingSimulatorKeyOrVersionIsAnErrorWithFileAndLine) {
  test::TempDir dir;
  test::WriteText(dir.File("s.yaml"), "seed: 1\nduration: 10\n");
  auto r = test::RunCommand(Kestrel() + " simulate " + dir.File("s.yaml") + " -o " + dir.File("out"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(dir.File("s.yaml") + ":1:1: kestrel_scenario: missing"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(dir.File("s.yaml") + ":1:1: simulator: missing"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("2 configuration errors"), std::string::npos) << r.output;
  test::WriteText(dir.File("v.yaml"), "kestrel_scenario: 2\nsimulator: [a, b]\n");
  r = test::RunCommand(Kestrel() + " simulate " + dir.File("v.yaml") + " -o " + dir.File("out"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(dir.File("v.yaml") + ":1:19: kestrel_scenario: expected the scenario format version 1, found '2'"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find(dir.File("v.yaml") + ":2:12: simulator: expected the simulator program"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir.File("out")));
}

TEST(Simulate, MissingProgramNamesWhatWasSearched) {
  test::TempDir dir;
  test::WriteText(dir.File("s.yaml"), "kestrel_scenario: 1\nsimulator: kestrel-no-such-sim\n");
  auto r = test::RunCommand("PATH=/nonexistent-a:/nonexistent-b " + Kestrel() + " simulate " + dir.File("s.yaml") +
                            " -o " + dir.File("out"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const std::string bin = fs::path(KESTREL_BIN).parent_path().string();
  EXPECT_NE(r.output.find(dir.File("s.yaml") + ":2:12: simulator: program 'kestrel-no-such-sim' not found next to kestrel (in " +
                          bin + ") or on PATH (/nonexistent-a:/nonexistent-b)"),
            std::string::npos) << r.output;
  test::WriteText(dir.File("p.yaml"), "kestrel_scenario: 1\nsimulator: ./no/such/sim\n");
  r = test::RunCommand(Kestrel() + " simulate " + dir.File("p.yaml") + " -o " + dir.File("out"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(dir.File("p.yaml") + ":2:12: simulator: program not found: " + dir.File("no/such/sim")),
            std::string::npos) << r.output;
}

TEST(Simulate, BadSetAndMissingFileAreConfigurationErrors) {
  test::TempDir dir;
  const std::string sim = WriteFakeSimulator(dir);
  test::WriteText(dir.File("s.yaml"), "kestrel_scenario: 1\nsimulator: " + sim + "\n");
  auto r = test::RunCommand(Kestrel() + " simulate " + dir.File("s.yaml") + " -o " + dir.File("out") + " --set novalue");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("<command line: --set novalue>: expected key.path=value"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.File("argv.txt")));
  r = test::RunCommand(Kestrel() + " simulate " + dir.File("nope.yaml") + " -o " + dir.File("out"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(dir.File("nope.yaml") + ": scenario file not found"), std::string::npos) << r.output;
  EXPECT_NE(test::RunCommand(Kestrel() + " simulate " + dir.File("s.yaml")).exit_code, 0);  // -o is required
}

// An experiment with scenario: {file:, set:}: each seed is `kestrel simulate
// FILE -o DATA --seed N --set ...`; the fake simulator then writes real data
// (kestrel-figure8-sim) so that the runs succeed.
TEST(Simulate, ExperimentWithAScenarioFile) {
  test::TempDir dir;
  const std::string sim =
      WriteFakeSimulator(dir, "fake-sim", "exec " + std::string(KESTREL_SIM_BIN) + " --seed \"$seed\" -o \"$out\" --duration 15 >/dev/null");
  test::WriteText(dir.File("scenarios/base.yaml"), "kestrel_scenario: 1\nsimulator: " + sim + "\nduration: 150\n");
  test::WriteText(dir.File("scenarios/short.yaml"), "extends: base.yaml\nduration: 15\n");
  test::WriteText(dir.File("exp/exp.yaml"),
                  "kestrel_experiment: 1\n"
                  "name: fake\n"
                  "pipeline: " + std::string(KESTREL_SOURCE_DIR) + "/examples/figure8/pipeline.yaml\n"
                  "scenario:\n"
                  "  file: ../scenarios/short.yaml\n"
                  "  set: {lidar.rate_hz: 5, output: {csv: true}, label: \"true\"}\n"
                  "seeds: [4]\n"
                  "metrics: {body: uav, frame: enu}\n"
                  "figures: false\n"
                  "variants:\n"
                  "  base: {}\n");
  auto r = test::RunCommand(Kestrel() + " experiment -q " + dir.File("exp/exp.yaml") + " -j 1 -o " + dir.File("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string data = dir.File("out/data/seed_4");
  EXPECT_EQ(Lines(dir.File("argv.txt")),
            (std::vector<std::string>{dir.File("scenarios/short.yaml"), "-o", data, "--seed", "4", "--set",
                                      "lidar.rate_hz=5", "--set", "output={csv: true}", "--set", "label=\"true\""}));
  EXPECT_TRUE(fs::exists(data + "/.ok"));
  EXPECT_TRUE(fs::exists(data + "/.done"));
  EXPECT_TRUE(fs::exists(dir.File("out/runs/base/seed_4/.done")));
  const std::string prov = test::ReadText(dir.File("out/runs/base/seed_4/provenance.json"));
  EXPECT_NE(prov.find("\"file\": \"" + dir.File("scenarios/short.yaml") + "\""), std::string::npos) << prov;
  EXPECT_NE(prov.find("\"lidar.rate_hz=5\""), std::string::npos) << prov;
  const std::string resolved = test::ReadText(dir.File("out/scenario.resolved.yaml"));
  EXPECT_NE(resolved.find("duration: 15"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("rate_hz: 5"), std::string::npos) << resolved;

  // --seeds 2 replaces the file's seeds with 1 and 2.
  r = test::RunCommand(Kestrel() + " experiment -q " + dir.File("exp/exp.yaml") + " -j 1 --seeds 2 -o " +
                       dir.File("out2"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir.File("out2/runs/base/seed_1/.done")));
  EXPECT_TRUE(fs::exists(dir.File("out2/runs/base/seed_2/.done")));
  EXPECT_FALSE(fs::exists(dir.File("out2/runs/base/seed_4")));
}

TEST(Simulate, ExperimentScenarioFileErrors) {
  test::TempDir dir;
  test::WriteText(dir.File("no_sim.yaml"), "kestrel_scenario: 1\n");
  auto experiment = [&](const std::string& scenario) {
    return "kestrel_experiment: 1\nname: x\npipeline: " + std::string(KESTREL_SOURCE_DIR) +
           "/examples/figure8/pipeline.yaml\n" + scenario + "seeds: [1]\nvariants: {a: {}}\n";
  };
  test::WriteText(dir.File("missing.yaml"), experiment("scenario: {file: nope.yaml}\n"));
  auto r = test::RunCommand(Kestrel() + " experiment " + dir.File("missing.yaml") + " -o " + dir.File("out"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(dir.File("missing.yaml") + ":4:18: scenario.file: file not found: " + dir.File("nope.yaml")),
            std::string::npos) << r.output;
  test::WriteText(dir.File("nosim.yaml"), experiment("scenario: {file: no_sim.yaml}\n"));
  r = test::RunCommand(Kestrel() + " experiment " + dir.File("nosim.yaml") + " -o " + dir.File("out"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(dir.File("no_sim.yaml") + ":1:1: simulator: missing"), std::string::npos) << r.output;
  test::WriteText(dir.File("both.yaml"), experiment("scenario: {file: no_sim.yaml, program: x}\n"));
  r = test::RunCommand(Kestrel() + " experiment " + dir.File("both.yaml") + " -o " + dir.File("out"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(dir.File("both.yaml") + ":4:31: scenario.program: scenario.file runs the file's simulator"),
            std::string::npos) << r.output;
}

}  // namespace
}  // namespace kestrel
