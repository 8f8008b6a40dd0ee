#include <gtest/gtest.h>

#include "config/config_node.hpp"
#include "test_support.hpp"

namespace kestrel::config {
namespace {

TEST(ConfigNode, RemembersFileLineAndColumn) {
  Node n = ParseYaml("a: 1\nb:\n  c: [1, 2]\n  d: \"true\"\n", "p.yaml");
  ASSERT_TRUE(n.IsMap());
  EXPECT_EQ(n.Find("a")->where.ToString(), "p.yaml:1:4");
  const Node* c = n.Find("b")->Find("c");
  ASSERT_TRUE(c && c->IsSequence());
  EXPECT_EQ(c->items[1].where.ToString(), "p.yaml:3:10");
  EXPECT_TRUE(n.Find("b")->Find("d")->quoted);
  EXPECT_EQ(n.FindEntry("b")->key_where.ToString(), "p.yaml:2:1");
}

TEST(ConfigNode, DuplicateKeyIsAnErrorWithItsPosition) {
  try {
    ParseYaml("a: 1\nb: 2\na: 3\n", "dup.yaml");
    FAIL() << "expected an error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "dup.yaml:3:1: a: key given twice in the same mapping");
  }
}

TEST(ConfigNode, SyntaxErrorNamesThePosition) {
  try {
    ParseYaml("a: [1, 2\nb: 3\n", "bad.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("invalid YAML"), std::string::npos);
  }
}

TEST(ConfigNode, ExtendsDeepMergesAndKeepsOrigins) {
  test::TempDir dir;
  test::WriteText(dir.File("base.yaml"), "x: {a: 1, b: 2}\nlist: [1, 2]\nkeep: k\n");
  test::WriteText(dir.File("sub/child.yaml"), "extends: ../base.yaml\nx: {b: 20, c: 30}\nlist: [9]\n");
  Node n = LoadWithExtends(dir.File("sub/child.yaml"));
  EXPECT_EQ(n.Find("x")->Find("a")->scalar, "1");
  EXPECT_EQ(n.Find("x")->Find("b")->scalar, "20");
  EXPECT_EQ(n.Find("x")->Find("c")->scalar, "30");
  ASSERT_EQ(n.Find("list")->items.size(), 1u);  // sequences replace
  EXPECT_EQ(n.Find("keep")->scalar, "k");
  EXPECT_EQ(n.Find("x")->Find("a")->where.file, dir.File("base.yaml"));
  EXPECT_EQ(n.Find("x")->Find("b")->where.file, dir.File("sub/child.yaml"));
  EXPECT_FALSE(n.Find("extends"));
}

TEST(ConfigNode, NullInOverlayRemovesKey) {
  Node base = ParseYaml("a: 1\nb: 2\n", "b.yaml");
  DeepMerge(base, ParseYaml("a: ~\n", "o.yaml"));
  EXPECT_FALSE(base.Find("a"));
  EXPECT_TRUE(base.Find("b"));
}

TEST(ConfigNode, ExtendsCycleIsAnError) {
  test::TempDir dir;
  test::WriteText(dir.File("a.yaml"), "extends: b.yaml\n");
  test::WriteText(dir.File("b.yaml"), "extends: a.yaml\n");
  EXPECT_THROW(LoadWithExtends(dir.File("a.yaml")), ConfigError);
}

TEST(ConfigNode, MissingBaseFileIsAnError) {
  test::TempDir dir;
  test::WriteText(dir.File("a.yaml"), "kestrel: 1\nextends: nope.yaml\n");
  try {
    LoadWithExtends(dir.File("a.yaml"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("a.yaml:2:10: extends: file not found"), std::string::npos) << e.what();
  }
}

TEST(ConfigNode, OverrideSetsNestedValuesAndParsesYaml) {
  Node n = ParseYaml("factors: {lidar: {sigma: 0.1}}\n", "p.yaml");
  ApplyOverride(n, "factors.lidar.sigma=[0.01, 0.2, 0.2]");
  ApplyOverride(n, "factors.hover.enabled=false");
  const Node* s = n.Find("factors")->Find("lidar")->Find("sigma");
  ASSERT_TRUE(s->IsSequence());
  EXPECT_EQ(s->items[2].scalar, "0.2");
  EXPECT_EQ(s->where.file, "<command line: --set factors.lidar.sigma=[0.01, 0.2, 0.2]>");
  EXPECT_EQ(n.Find("factors")->Find("hover")->Find("enabled")->scalar, "false");
  EXPECT_THROW(ApplyOverride(n, "novalue"), ConfigError);
}

// Regression (ASan: heap-use-after-free in ApplyOverride): the parsed value
// "v: <text>" was assigned from its own entry. Mappings and lists as values
// make the freed entry large enough for the read to return garbage.
TEST(ConfigNode, OverrideWithNestedValuesKeepsEveryPart) {
  Node n = ParseYaml("factors: {lidar: {sigma: 0.1}}\n", "p.yaml");
  ApplyOverride(n, "factors.lidar.robust={loss: huber, scale: 0.3, extra: [1, 2, {k: v}]}");
  ApplyOverride(n, "factors.lidar.sigma=[0.01, 0.2, 0.2]");
  ApplyOverride(n, "outputs.dir=results/x");
  const Node* r = n.Find("factors")->Find("lidar")->Find("robust");
  ASSERT_TRUE(r && r->IsMap());
  EXPECT_EQ(r->Find("loss")->scalar, "huber");
  EXPECT_EQ(r->Find("scale")->scalar, "0.3");
  const Node* extra = r->Find("extra");
  ASSERT_TRUE(extra && extra->IsSequence());
  ASSERT_EQ(extra->items.size(), 3u);
  EXPECT_EQ(extra->items[2].Find("k")->scalar, "v");
  EXPECT_EQ(n.Find("outputs")->Find("dir")->scalar, "results/x");
  EXPECT_EQ(n.Find("factors")->Find("lidar")->Find("sigma")->items.size(), 3u);
}

TEST(ConfigNode, ResolvesPathsAgainstTheirFile) {
  SourceLocation w{"/a/b/p.yaml", 1, 1};
  EXPECT_EQ(ResolvePath("data/x.csv", w), "/a/b/data/x.csv");
  EXPECT_EQ(ResolvePath("../x", w), "/a/x");
  EXPECT_EQ(ResolvePath("/abs", w), "/abs");
}

TEST(ConfigNode, EmitsYamlThatParsesBack) {
  Node n = ParseYaml("a: 1\nb: [1, 2]\nc: {d: \"x y\", e: \"true\"}\n", "p.yaml");
  Node back = ParseYaml(ToYaml(n), "q.yaml");
  EXPECT_EQ(back.Find("c")->Find("d")->scalar, "x y");
  EXPECT_TRUE(back.Find("c")->Find("e")->quoted);
  EXPECT_EQ(back.Find("b")->items.size(), 2u);
}

}  // namespace
}  // namespace kestrel::config
