// Bounded configuration (issue 12): no pipeline file can exhaust the machine
// or block it, and merging stays linear. Each bound is an error naming the
// file (and line), never bad_alloc, a hang or a silently empty base.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <functional>
#include <string>

#include "config/config_node.hpp"
#include "test_support.hpp"

namespace kestrel::config {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ConfigBounds, NestedAliasesStopAtTheValueBudget) {
  // Nine levels of ten aliases each would expand to 1e9 values.
  std::string y = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    const std::string p = "*a" + std::to_string(i - 1);
    y += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + p;
    for (int k = 1; k < 10; ++k) y += ", " + p;
    y += "]\n";
  }
  const std::string e = ErrorOf([&] { ParseYaml(y, "bomb.yaml"); });
  EXPECT_NE(e.find("bomb.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("more than 100000 values in one file (nested YAML aliases?)"), std::string::npos) << e;
}

TEST(ConfigBounds, DeepNestingIsAnError) {
  std::string y = "a: ";
  for (int i = 0; i < 200; ++i) y += "[";
  for (int i = 0; i < 200; ++i) y += "]";
  const std::string e = ErrorOf([&] { ParseYaml(y + "\n", "deep.yaml"); });
  EXPECT_NE(e.find("deep.yaml:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("nested more than 64 levels deep"), std::string::npos) << e;
}

TEST(ConfigBounds, AnOrdinaryAliasStillWorks) {
  Node n = ParseYaml("noise: &n {accel: 0.02}\nother: *n\n", "ok.yaml");
  EXPECT_EQ(n.Find("other")->Find("accel")->scalar, "0.02");
}

TEST(ConfigBounds, DirectoryFifoAndDeviceAreNotYamlFiles) {
  test::TempDir dir;
  std::filesystem::create_directories(dir.File("adir"));
  ASSERT_EQ(mkfifo(dir.File("fifo").c_str(), 0600), 0);
  EXPECT_NE(ErrorOf([&] { LoadYamlFile(dir.File("adir")); }).find("is a directory, not a YAML file"), std::string::npos);
  // Opening the FIFO would block until a writer came: it must not be opened.
  EXPECT_NE(ErrorOf([&] { LoadYamlFile(dir.File("fifo")); }).find("not a regular file"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { LoadYamlFile("/dev/zero"); }).find("/dev/zero: not a regular file"), std::string::npos);
  // As extends targets: the error names where the base was named.
  test::WriteText(dir.File("a.yaml"), "kestrel: 1\nextends: [adir, fifo, /dev/zero]\n");
  const std::string e = ErrorOf([&] { LoadWithExtends(dir.File("a.yaml")); });
  EXPECT_NE(e.find("a.yaml:2:11: extends: a directory, not a YAML file: "), std::string::npos) << e;
  test::WriteText(dir.File("b.yaml"), "kestrel: 1\nextends: fifo\n");
  EXPECT_NE(ErrorOf([&] { LoadWithExtends(dir.File("b.yaml")); }).find("b.yaml:2:10: extends: not a regular file (a FIFO or device)"),
            std::string::npos);
}

TEST(ConfigBounds, ExtendsDepthAndFileCountAreBounded) {
  test::TempDir dir;
  // A chain of 20 files, each extending the next.
  for (int i = 0; i < 20; ++i)
    test::WriteText(dir.File("c" + std::to_string(i) + ".yaml"),
                    "k" + std::to_string(i) + ": 1\n" + (i < 19 ? "extends: c" + std::to_string(i + 1) + ".yaml\n" : ""));
  std::string e = ErrorOf([&] { LoadWithExtends(dir.File("c0.yaml")); });
  EXPECT_NE(e.find("c16.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("extends nested more than 16 files deep (a limit)"), std::string::npos) << e;
  // 16 deep is fine.
  EXPECT_EQ(ErrorOf([&] { LoadWithExtends(dir.File("c4.yaml")); }), "(no error)");
  // Lists of bases that extend lists of bases: 10 x 10 x 10 reads, refused early.
  test::WriteText(dir.File("leaf.yaml"), "x: 1\n");
  std::string l1 = "extends: [", l2 = "extends: [";
  for (int i = 0; i < 10; ++i) {
    l1 += std::string(i ? ", " : "") + "l2.yaml";
    l2 += std::string(i ? ", " : "") + "leaf.yaml";
  }
  test::WriteText(dir.File("l1.yaml"), l1 + "]\n");
  test::WriteText(dir.File("l2.yaml"), l2 + "]\n");
  test::WriteText(dir.File("top.yaml"), "extends: [l1.yaml, l1.yaml, l1.yaml]\n");
  e = ErrorOf([&] { LoadWithExtends(dir.File("top.yaml")); });
  EXPECT_NE(e.find("extends that read more than 64 files (counting a file each time it is named; a limit)"),
            std::string::npos) << e;
}

TEST(ConfigBounds, AFileLargerThanTheLimitIsRefusedUnread) {
  test::TempDir dir;
  test::WriteText(dir.File("big.yaml"), "# " + std::string(kMaxFileBytes, 'x') + "\nkestrel: 1\n");
  EXPECT_NE(ErrorOf([&] { LoadYamlFile(dir.File("big.yaml")); }).find("larger than 8 MiB"), std::string::npos);
}

TEST(ConfigBounds, MergingManyKeysKeepsOrderOverridesAndRemovals) {
  // 40000 keys through extends took 7.1 s with a scan per key; the merge is
  // now by an index. Here: its result, key by key.
  std::string base = "m:\n", over = "m:\n";
  for (int i = 0; i < 40000; ++i) base += "  k" + std::to_string(i) + ": " + std::to_string(i) + "\n";
  for (int i = 39999; i >= 0; i -= 2) over += "  k" + std::to_string(i) + ": o" + std::to_string(i) + "\n";
  over += "  k0: ~\n  new: n\n";
  Node b = ParseYaml(base, "base.yaml");
  DeepMerge(b, ParseYaml(over, "over.yaml"));
  const Node& m = *b.Find("m");
  ASSERT_EQ(m.entries.size(), 40000u);  // k0 removed, "new" appended
  EXPECT_EQ(m.entries.front().key, "k1");
  EXPECT_EQ(m.entries.front().value.scalar, "o1");
  EXPECT_EQ(m.entries[1].key, "k2");
  EXPECT_EQ(m.entries[1].value.scalar, "2");
  EXPECT_EQ(m.entries[1].value.where.file, "base.yaml");
  EXPECT_EQ(m.Find("k39999")->scalar, "o39999");
  EXPECT_EQ(m.Find("k39999")->where.file, "over.yaml");
  EXPECT_EQ(m.entries.back().key, "new");
}

}  // namespace
}  // namespace kestrel::config
