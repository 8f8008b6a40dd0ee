// io/output_stage.hpp: a run's files reach the folder together; a commit that a
// killed run left half done is finished by the next run (roll-forward).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "io/output_stage.hpp"
#include "test_support.hpp"

namespace kestrel {
namespace {
namespace fs = std::filesystem;

TEST(OutputStage, CommitMovesTheRunsFilesInAndDropsThePreviousRunsOthers) {
  test::TempDir dir;
  const std::string out = dir.File("out");
  {
    OutputStage first(out);
    test::WriteText(first.path() + "/a.txt", "first a");
    test::WriteText(first.path() + "/only_first.txt", "first");
    const auto files = first.Commit({first.path() + "/a.txt", first.path() + "/only_first.txt"});
    EXPECT_EQ(files, (std::vector<std::string>{out + "/a.txt", out + "/only_first.txt"}));
  }
  EXPECT_EQ(test::ReadText(out + "/a.txt"), "first a");
  test::WriteText(out + "/user_notes.txt", "not a run's");
  {
    OutputStage second(out);
    test::WriteText(second.path() + "/a.txt", "second a");
    // Nothing of the second run is in the folder before its commit.
    EXPECT_EQ(test::ReadText(out + "/a.txt"), "first a");
    second.Commit({second.path() + "/a.txt"});
  }
  EXPECT_EQ(test::ReadText(out + "/a.txt"), "second a");
  EXPECT_FALSE(fs::exists(out + "/only_first.txt")) << "the previous run's file stayed beside the new run's";
  EXPECT_TRUE(fs::exists(out + "/user_notes.txt")) << "a file no run wrote was removed";
  EXPECT_EQ(test::ReadText(out + "/.kestrel-manifest"), "a.txt\n");
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().rfind(".kestrel-stage.", 0), std::string::npos) << e.path();
}

// The state a run killed in the middle of its renames leaves: the journal, one
// file moved, the others still staged, the previous run's extra file there.
TEST(OutputStage, TheNextRunFinishesAnInterruptedCommit) {
  test::TempDir dir;
  const std::string out = dir.File("out");
  fs::create_directories(out + "/.kestrel-stage.999999999");
  test::WriteText(out + "/summary.json", "new summary");  // already moved
  test::WriteText(out + "/.kestrel-stage.999999999/trajectory.tum", "new trajectory");
  test::WriteText(out + "/old_only.csv", "old");
  test::WriteText(out + "/.kestrel-manifest", "summary.json\nold_only.csv\ntrajectory.tum\n");
  test::WriteText(out + "/.kestrel-commit",
                  "stage .kestrel-stage.999999999\nput summary.json\nput trajectory.tum\ndrop old_only.csv\n"
                  "drop ../outside.txt\n");
  test::WriteText(dir.File("outside.txt"), "a journal names nothing outside its folder");
  OutputStage next(out);
  EXPECT_TRUE(next.recovered());
  EXPECT_EQ(test::ReadText(out + "/summary.json"), "new summary");
  EXPECT_EQ(test::ReadText(out + "/trajectory.tum"), "new trajectory");
  EXPECT_FALSE(fs::exists(out + "/old_only.csv"));
  EXPECT_FALSE(fs::exists(out + "/.kestrel-commit"));
  EXPECT_FALSE(fs::exists(out + "/.kestrel-stage.999999999"));
  EXPECT_TRUE(fs::exists(dir.File("outside.txt")));
  EXPECT_EQ(test::ReadText(out + "/.kestrel-manifest"), "summary.json\ntrajectory.tum\n");
}

TEST(OutputStage, AnAbandonedStageLeavesThePreviousRunsFiles) {
  test::TempDir dir;
  const std::string out = dir.File("out");
  {
    OutputStage first(out);
    test::WriteText(first.path() + "/pipeline.resolved.yaml", "first");
    first.Commit({first.path() + "/pipeline.resolved.yaml"});
  }
  {
    OutputStage failed(out);
    test::WriteText(failed.path() + "/pipeline.resolved.yaml", "failed");
    test::WriteText(failed.path() + "/summary.json", "half");
    failed.Abandon("pipeline.resolved.yaml", "pipeline.failed.yaml");
  }
  EXPECT_EQ(test::ReadText(out + "/pipeline.resolved.yaml"), "first");
  EXPECT_EQ(test::ReadText(out + "/pipeline.failed.yaml"), "failed");
  EXPECT_FALSE(fs::exists(out + "/summary.json"));
  // A stage whose run is gone (destroyed without commit: an exception) is removed.
  std::string path;
  {
    OutputStage lost(out);
    path = lost.path();
    test::WriteText(path + "/x", "x");
  }
  EXPECT_FALSE(fs::exists(path));
}

}  // namespace
}  // namespace kestrel
