// kestrel/params_file.hpp: a program's own YAML file (a scenario) through the
// pipeline machinery: extends, --set, defaults, every error with file:line.
#include "kestrel/params_file.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace kestrel {
namespace {

ParamSchema ScenarioSchema() {
  ParamSchema s;
  s.Int("seed", "", "random seed").Default(1);
  s.Double("duration", "s", "length of the scenario").Default(150).Min(0, false);
  ParamSchema lidar;
  lidar.Double("rate_hz", "Hz", "detection rate").Default(10).Min(0, false).Max(100);
  lidar.Double("sigma", "m", "detection noise").Default(0.05).Min(0, false);
  s.Struct("lidar", lidar, "LiDAR detections");
  ParamSchema output;
  output.Bool("bag", "write a ROS bag").Default(true);
  output.Bool("csv", "write CSV files").Default(false);
  s.Struct("output", output, "what to write");
  s.Path("terrain", "a terrain file").Optional();
  return s;
}

const std::set<std::string> kReserved = {"kestrel_scenario", "simulator"};

std::vector<std::string> Messages(const ConfigError& e) {
  std::vector<std::string> m;
  for (const auto& d : e.diagnostics()) m.push_back(d.ToString());
  return m;
}

ConfigError ErrorOf(const std::string& path, const std::vector<std::string>& sets = {}) {
  try {
    LoadParamsFile(path, ScenarioSchema(), sets, kReserved);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a ConfigError for " << path;
  return ConfigError(SourceLocation{}, "", "none");
}

bool Contains(const std::vector<std::string>& all, const std::string& want) {
  for (const auto& m : all)
    if (m == want) return true;
  return false;
}

std::string Join(const std::vector<std::string>& all) {
  std::string s;
  for (const auto& m : all) s += m + "\n";
  return s;
}

TEST(ParamsFile, NoFileGivesTheDefaults) {
  Params p = LoadParamsFile("", ScenarioSchema());
  EXPECT_EQ(p.Int("seed"), 1);
  EXPECT_DOUBLE_EQ(p.Double("duration"), 150);
  EXPECT_DOUBLE_EQ(p.Struct("lidar").Double("rate_hz"), 10);
  EXPECT_TRUE(p.Struct("output").Bool("bag"));
  EXPECT_FALSE(p.Struct("output").Bool("csv"));
  EXPECT_FALSE(p.Has("terrain"));
}

TEST(ParamsFile, NoFileWithOverrides) {
  Params p = LoadParamsFile("", ScenarioSchema(), {"seed=7", "lidar.rate_hz=5", "output={csv: true}"});
  EXPECT_EQ(p.Int("seed"), 7);
  EXPECT_DOUBLE_EQ(p.Struct("lidar").Double("rate_hz"), 5);
  EXPECT_DOUBLE_EQ(p.Struct("lidar").Double("sigma"), 0.05);
  EXPECT_TRUE(p.Struct("output").Bool("csv"));
  EXPECT_EQ(p.Where("seed").file, "<command line: --set seed=7>");
}

TEST(ParamsFile, ReadsTheFileFillsDefaultsAndSkipsReservedKeys) {
  test::TempDir dir;
  test::WriteText(dir.File("s.yaml"),
                  "kestrel_scenario: 1\nsimulator: my-sim\nseed: 3\nlidar: {rate_hz: 20}\nterrain: maps/t.txt\n");
  Params p = LoadParamsFile(dir.File("s.yaml"), ScenarioSchema(), {}, kReserved);
  EXPECT_EQ(p.Int("seed"), 3);
  EXPECT_DOUBLE_EQ(p.Struct("lidar").Double("rate_hz"), 20);
  EXPECT_DOUBLE_EQ(p.Struct("lidar").Double("sigma"), 0.05);  // default inside a given struct
  EXPECT_DOUBLE_EQ(p.Double("duration"), 150);
  EXPECT_EQ(p.String("terrain"), dir.File("maps/t.txt"));     // relative to the file
  EXPECT_FALSE(p.Has("simulator"));
  EXPECT_EQ(p.Where("seed").ToString(), dir.File("s.yaml") + ":3:7");
}

TEST(ParamsFile, ExtendsAndOverridesInOrder) {
  test::TempDir dir;
  test::WriteText(dir.File("base.yaml"), "kestrel_scenario: 1\nsimulator: my-sim\nduration: 60\nlidar: {rate_hz: 20, sigma: 0.1}\n");
  test::WriteText(dir.File("sub/short.yaml"), "extends: ../base.yaml\nduration: 30\nlidar: {sigma: 0.2}\n");
  Params p = LoadParamsFile(dir.File("sub/short.yaml"), ScenarioSchema(), {"lidar.sigma=0.3", "seed=9"}, kReserved);
  EXPECT_DOUBLE_EQ(p.Double("duration"), 30);
  EXPECT_DOUBLE_EQ(p.Struct("lidar").Double("rate_hz"), 20);  // from the base
  EXPECT_DOUBLE_EQ(p.Struct("lidar").Double("sigma"), 0.3);   // the override wins
  EXPECT_EQ(p.Int("seed"), 9);
  EXPECT_EQ(p.Struct("lidar").Where("rate_hz").file, dir.File("base.yaml"));
  EXPECT_EQ(p.Where("duration").file, dir.File("sub/short.yaml"));
}

TEST(ParamsFile, WrongTypeNamesFileLineColumnAndKey) {
  test::TempDir dir;
  test::WriteText(dir.File("s.yaml"), "kestrel_scenario: 1\nlidar:\n  rate_hz: fast\n");
  auto m = Messages(ErrorOf(dir.File("s.yaml")));
  ASSERT_EQ(m.size(), 1u) << Join(m);
  EXPECT_EQ(m[0], dir.File("s.yaml") + ":3:12: lidar.rate_hz: expected a finite number (Hz), found 'fast'");
}

TEST(ParamsFile, UnknownKeyWithSuggestion) {
  test::TempDir dir;
  test::WriteText(dir.File("s.yaml"), "seed: 1\ndurration: 60\n");
  auto m = Messages(ErrorOf(dir.File("s.yaml")));
  ASSERT_EQ(m.size(), 1u) << Join(m);
  EXPECT_EQ(m[0].rfind(dir.File("s.yaml") + ":2:1: durration: unknown key (did you mean 'duration'?); expected one of: ", 0), 0u)
      << m[0];
}

TEST(ParamsFile, ValueOutOfRange) {
  test::TempDir dir;
  test::WriteText(dir.File("s.yaml"), "duration: -5\nlidar: {rate_hz: 500}\n");
  auto m = Messages(ErrorOf(dir.File("s.yaml")));
  EXPECT_TRUE(Contains(m, dir.File("s.yaml") + ":1:11: duration: expected a number > 0, found -5")) << Join(m);
  EXPECT_TRUE(Contains(m, dir.File("s.yaml") + ":2:18: lidar.rate_hz: expected a number <= 100, found 500")) << Join(m);
}

TEST(ParamsFile, BadSetIsReportedWithTheOtherErrors) {
  test::TempDir dir;
  test::WriteText(dir.File("s.yaml"), "seed: one\n");
  auto m = Messages(ErrorOf(dir.File("s.yaml"), {"noequals", "lidar.rat_hz=3", "lidar.sigma=-1", "output.csv=maybe"}));
  EXPECT_TRUE(Contains(m, "<command line: --set noequals>: expected key.path=value")) << Join(m);
  EXPECT_TRUE(Contains(m, dir.File("s.yaml") + ":1:7: seed: expected an integer, found 'one'")) << Join(m);
  bool suggestion = false;
  for (const auto& s : m)
    suggestion |= s.rfind("<command line: --set lidar.rat_hz=3>: lidar.rat_hz: unknown key (did you mean 'rate_hz'?)", 0) == 0;
  EXPECT_TRUE(suggestion) << Join(m);
  EXPECT_TRUE(Contains(m, "<command line: --set lidar.sigma=-1>: lidar.sigma: expected a number > 0, found -1")) << Join(m);
  EXPECT_TRUE(Contains(m, "<command line: --set output.csv=maybe>: output.csv: expected true or false, found 'maybe'"))
      << Join(m);
  EXPECT_EQ(m.size(), 5u) << Join(m);
}

TEST(ParamsFile, ReservedKeysAreOnlyAcceptedWhenReserved) {
  test::TempDir dir;
  test::WriteText(dir.File("s.yaml"), "simulator: my-sim\n");
  EXPECT_NO_THROW(LoadParamsFile(dir.File("s.yaml"), ScenarioSchema(), {}, kReserved));
  EXPECT_THROW(LoadParamsFile(dir.File("s.yaml"), ScenarioSchema()), ConfigError);
}

TEST(ParamsFile, MissingFileAndBadExtends) {
  test::TempDir dir;
  auto m = Messages(ErrorOf(dir.File("nope.yaml")));
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0], dir.File("nope.yaml") + ": file not found");
  test::WriteText(dir.File("s.yaml"), "extends: missing.yaml\n");
  m = Messages(ErrorOf(dir.File("s.yaml")));
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0], dir.File("s.yaml") + ":1:10: extends: file not found: " + dir.File("missing.yaml"));
}

TEST(ParamsFile, RequiredParameterMissing) {
  ParamSchema s;
  s.Double("duration", "s", "length").Min(0, false);
  try {
    LoadParamsFile("", s);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "<command line>: duration: required double is missing (s): length");
  }
}

TEST(ParamsFile, MarkdownTable) {
  const std::string md = ParamsMarkdown(ScenarioSchema());
  EXPECT_EQ(md.rfind("| key | type | unit | default | range | meaning |\n|---|---|---|---|---|---|\n", 0), 0u) << md;
  EXPECT_NE(md.find("| `duration` | double | s | `150` | > 0 | length of the scenario |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| `lidar.rate_hz` | double | Hz | `10` | > 0, <= 100 | detection rate |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| `terrain` | path |  | optional |  | a terrain file |\n"), std::string::npos) << md;
}

}  // namespace
}  // namespace kestrel
