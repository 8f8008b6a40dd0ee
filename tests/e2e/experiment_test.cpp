// `kestrel experiment` end to end on a short simulated scenario: two
// variants, two seeds; every table and figure file; a failing variant is
// reported while the others finish; a killed experiment resumes.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "test_support.hpp"

namespace kestrel {
namespace {

namespace fs = std::filesystem;

std::string Experiment(const std::string& extra_variant = "") {
  return "kestrel_experiment: 1\n"
         "name: small\n"
         "pipeline: " + std::string(KESTREL_SOURCE_DIR) + "/configs/study/uav_ugv.yaml\n"
         "scenario: {program: " + std::string(KESTREL_UAV_UGV_SIM_BIN) + ", args: [--set, duration=30, --set, output.bag=false, --set, output.csv=true]}\n"
         "seeds: [1, 2]\n"
         "variants:\n"
         "  lidar: {set: {factors.uwb.enabled: false, factors.badger.enabled: false}}\n"
         "  uwb_alt_hover: {set: {factors.altimeter.enabled: true, factors.hover.enabled: true}}\n" + extra_variant;
}

int Lines(const std::string& path) {
  std::istringstream in(test::ReadText(path));
  std::string line;
  int n = 0;
  while (std::getline(in, line)) ++n;
  return n;
}

TEST(Experiment, ProducesEveryTableAndFigure) {
  test::TempDir dir;
  test::WriteText(dir.File("exp.yaml"), Experiment());
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " experiment " + dir.File("exp.yaml") + " -j 2 -o " + dir.File("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("| lidar | 2 |"), std::string::npos) << r.output;
  for (const char* t : {"rms", "max"})
    for (const char* ext : {"md", "csv", "tex"}) {
      const std::string f = dir.File(std::string("out/tables/") + t + "." + ext);
      ASSERT_TRUE(fs::exists(f)) << f;
      EXPECT_NE(test::ReadText(f).find("uwb"), std::string::npos) << f;
    }
  EXPECT_NE(test::ReadText(dir.File("out/tables/rms.tex")).find("\\toprule"), std::string::npos);
  EXPECT_EQ(Lines(dir.File("out/metrics.csv")), 5);  // header + 2 variants x 2 seeds
  for (const char* v : {"lidar", "uwb_alt_hover"})
    for (const char* s : {"seed_1", "seed_2"}) {
      const std::string run = dir.File(std::string("out/runs/") + v + "/" + s);
      for (const char* f : {"run.yaml", "summary.json", "provenance.json", "pipeline.resolved.yaml", ".done"})
        EXPECT_TRUE(fs::exists(run + "/" + f)) << run << "/" << f;
      EXPECT_NE(test::ReadText(run + "/provenance.json").find("\"git_revision\""), std::string::npos);
    }
  for (const char* fig : {"position_lidar", "attitude_lidar", "trajectory3d_lidar", "error_lidar",
                          "position_uwb_alt_hover", "rms_per_variant"})
    for (const char* ext : {".png", ".pdf"}) {
      const std::string f = dir.File(std::string("out/figures/") + fig + ext);
      ASSERT_TRUE(fs::exists(f)) << f << "\n" << r.output;
      EXPECT_GT(fs::file_size(f), 1000u) << f;
    }
}

TEST(Experiment, AFailingRunIsReportedAndTheOthersFinish) {
  test::TempDir dir;
  test::WriteText(dir.File("exp.yaml"), Experiment("  broken: {set: {factors.uwb.sigma: -1}}\n"));
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " experiment -q " + dir.File("exp.yaml") + " -j 2 -o " + dir.File("out"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("failed: broken/seed_1 failed (exit 1)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("| broken | 0 | -- |"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("| lidar | 2 |"), std::string::npos) << r.output;
  EXPECT_NE(test::ReadText(dir.File("out/runs/broken/seed_1/log.txt")).find("factors.uwb.sigma"), std::string::npos);
}

TEST(Experiment, AKilledExperimentResumesSkippingFinishedRuns) {
  test::TempDir dir;
  test::WriteText(dir.File("exp.yaml"), Experiment());
  const std::string cmd = std::string(KESTREL_BIN) + " experiment -q " + dir.File("exp.yaml") + " -j 1 -o " + dir.File("out");
  // Killed (SIGKILL to its whole process group: no clean-up of any kind) as
  // soon as its first run has finished.
  const std::string first = dir.File("out/runs/lidar/seed_1/.done");
  test::RunCommand("bash -c 'setsid " + cmd + " & pid=$!; for i in $(seq 600); do [ -e " + first +
                   " ] && break; sleep 0.05; done; kill -9 -- -$pid; wait'");
  int finished = 0;
  for (const char* v : {"lidar", "uwb_alt_hover"})
    for (const char* s : {"seed_1", "seed_2"})
      finished += fs::exists(dir.File(std::string("out/runs/") + v + "/" + s + "/.done"));
  ASSERT_GE(finished, 1);
  ASSERT_LT(finished, 4) << "the experiment finished before it was killed";
  auto r = test::RunCommand(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  if (finished > 0) EXPECT_NE(r.output.find("resuming: " + std::to_string(finished) + " finished run(s) kept"), std::string::npos) << r.output;
  EXPECT_EQ(Lines(dir.File("out/metrics.csv")), 5);
  EXPECT_EQ(test::ReadText(dir.File("out/metrics.csv")).find("failed"), std::string::npos);
  auto again = test::RunCommand(cmd);
  EXPECT_NE(again.output.find("resuming: 4 finished run(s) kept"), std::string::npos) << again.output;
  // The same experiment uninterrupted: the tables and metrics byte for byte.
  auto whole = test::RunCommand(std::string(KESTREL_BIN) + " experiment -q " + dir.File("exp.yaml") + " -j 2 -o " +
                                dir.File("whole"));
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  for (const char* f : {"metrics.csv", "tables/rms.md", "tables/rms.csv", "tables/rms.tex", "tables/max.md",
                        "tables/max.csv", "tables/max.tex"})
    EXPECT_EQ(test::ReadText(dir.File(std::string("out/") + f)), test::ReadText(dir.File(std::string("whole/") + f)))
        << f << " of the killed and resumed experiment differs from the uninterrupted one's";
}

// A sweep over a pipeline key and a scenario key, compared with a baseline:
// the grid's runs, each grid point's own data, the paired tables and the
// sweep figures.
TEST(Experiment, SweepWithPairedTablesAndFigures) {
  test::TempDir dir;
  test::WriteText(dir.File("exp.yaml"),
                  "kestrel_experiment: 1\n"
                  "name: sweep\n"
                  "pipeline: " + std::string(KESTREL_SOURCE_DIR) + "/configs/study/uav_ugv.yaml\n"
                  "scenario: {file: " + std::string(KESTREL_SOURCE_DIR) + "/configs/scenarios/uav_ugv.yaml, "
                  "set: {duration: 30, output.bag: false, output.csv: true}}\n"
                  "seeds: [1, 2, 3]\n"
                  "compare: {baseline: uwb}\n"
                  "variants: {uwb: {}}\n"
                  "sweep:\n"
                  "  hover:\n"
                  "    set: {factors.hover.enabled: true}\n"
                  "    grid: {factors.hover.sigma: {from: 0.01, to: 0.1, count: 2, log: true}, scenario.uwb.sigma: [0.05]}\n");
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " experiment -q " + dir.File("exp.yaml") + " -j 2 -o " + dir.File("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* v : {"| uwb | 3 |", "| hover-hover.sigma=0.01-uwb.sigma=0.05 | 3 |", "| hover-hover.sigma=0.1-uwb.sigma=0.05 | 3 |"})
    EXPECT_NE(r.output.find(v), std::string::npos) << v << "\n" << r.output;
  // The grid points simulate their own data (the scenario key), the baseline reads the experiment's.
  EXPECT_TRUE(fs::exists(dir.File("out/data/uwb.sigma=0.05/seed_3/.done")));
  EXPECT_TRUE(fs::exists(dir.File("out/data/seed_3/.done")));
  const std::string run = test::ReadText(dir.File("out/runs/hover-hover.sigma=0.1-uwb.sigma=0.05/seed_1/run.yaml"));
  EXPECT_NE(run.find("sigma: 0.1"), std::string::npos) << run;
  EXPECT_NE(run.find("data/uwb.sigma=0.05/seed_1"), std::string::npos) << run;
  const std::string paired = test::ReadText(dir.File("out/tables/paired_rms.md"));
  EXPECT_NE(paired.find("| hover-hover.sigma=0.01-uwb.sigma=0.05 | 3 |"), std::string::npos) << paired;
  EXPECT_NE(paired.find(", p 0."), std::string::npos) << paired;  // n 3: exact p of at least 0.25
  EXPECT_NE(paired.find("/3 |"), std::string::npos) << paired;
  EXPECT_EQ(paired.find("| uwb |"), std::string::npos) << "the baseline is not compared with itself";
  const std::string csv = test::ReadText(dir.File("out/tables/paired_rms.csv"));
  EXPECT_EQ(csv.rfind("variant,baseline,n,N_diff_mean,N_ci_low,N_ci_high,N_wilcoxon_p,N_better,", 0), 0u) << csv;
  for (const char* f : {"sweep_hover_hover.sigma.png", "sweep_hover_uwb.sigma.pdf", "position_uwb.png"})
    EXPECT_TRUE(fs::exists(dir.File(std::string("out/figures/") + f))) << f << "\n" << test::ReadText(dir.File("out/figures.log"));
  EXPECT_FALSE(fs::exists(dir.File("out/figures/position_hover-hover.sigma=0.1-uwb.sigma=0.05.png")))
      << "grid points get the sweep figures, not per-run ones";
}

TEST(Experiment, TheSlurmBackendSaysWhatIsMissing) {
  test::TempDir dir;
  test::WriteText(dir.File("exp.yaml"), Experiment());
  auto r = test::RunCommand("env PATH=/nonexistent " + std::string(KESTREL_BIN) + " experiment -q " + dir.File("exp.yaml") +
                            " --backend slurm -o " + dir.File("out"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("--backend slurm needs the Slurm commands sbatch, squeue and scancel (Debian package "
                          "slurm-client) on PATH"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir.File("out/runs"))) << "nothing runs without the backend";
}

// Killed with SIGKILL (no clean-up possible) while its simulators run: they
// die with it (PR_SET_PDEATHSIG in the process pool) instead of writing on
// into the folder a rerun uses.
TEST(Experiment, ChildrenDieWithAKilledExperiment) {
  test::TempDir dir;
  std::string exp = Experiment();
  exp.replace(exp.find("duration=30"), 11, "duration=3000");  // a simulation of several seconds
  test::WriteText(dir.File("exp.yaml"), exp);
  const std::string out = dir.File("out");
  const std::string cmd = std::string(KESTREL_BIN) + " experiment -q " + dir.File("exp.yaml") + " -j 2 -o " + out;
  // Start it, wait until a simulator of this experiment runs, kill the
  // experiment alone (not its process group), then count what is left
  // ("[d]ata": a pattern that does not match this shell's own command line).
  auto r = test::RunCommand("bash -c '" + cmd + " > /dev/null 2>&1 & pid=$!; "
                            "for i in $(seq 400); do pgrep -f -- \"" + out + "/[d]ata\" > /dev/null && break; sleep 0.05; done; "
                            "pgrep -f -- \"" + out + "/[d]ata\" > /dev/null && echo SIMULATING; "
                            "kill -9 $pid; wait $pid 2> /dev/null; sleep 1; "
                            "echo LEFT $(pgrep -f -- \"" + out + "/[d]ata\" | wc -l)'");
  ASSERT_NE(r.output.find("SIMULATING"), std::string::npos) << "no simulator was seen running:\n" << r.output;
  EXPECT_NE(r.output.find("LEFT 0"), std::string::npos) << r.output;
  test::RunCommand("pkill -9 -f -- \"" + out + "/[d]ata\"");  // whatever the outcome, nothing outlives the test
}

}  // namespace
}  // namespace kestrel
