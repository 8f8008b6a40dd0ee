#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "plugins/plugin_registry.hpp"
#include "test_support.hpp"

namespace kestrel {
namespace {

const std::string kRoot = KESTREL_TEST_PLUGIN_ROOT;

std::string ErrorOf(const std::vector<std::string>& dirs) {
  PluginRegistry r;
  try {
    r.Scan(dirs);
  } catch (const PluginError& e) {
    return e.what();
  }
  return "";
}

TEST(PluginRegistry, FindsTheBundledPlugins) {
  PluginRegistry r;
  r.Scan({KESTREL_BUNDLED_PLUGIN_DIR});
  for (const char* name : {"csv", "imu_preintegration", "position_prior"}) {
    const LoadedPlugin* p = r.Find(name);
    ASSERT_TRUE(p) << name;
    EXPECT_EQ(p->d().api_version, kPluginApiVersion);
    EXPECT_FALSE(p->d().version.empty());
  }
  EXPECT_EQ(r.Find("csv")->d().role, PluginRole::kDataSource);
  EXPECT_EQ(r.Find("imu_preintegration")->d().role, PluginRole::kMotionModel);
  EXPECT_EQ(r.Find("position_prior")->d().role, PluginRole::kFactor);
}

TEST(PluginRegistry, LoadsAPluginTheEngineBuildDoesNotKnow) {
  PluginRegistry r;
  r.Scan({kRoot + "/good"});
  const LoadedPlugin* p = r.Find("test_constant_position");
  ASSERT_TRUE(p);
  EXPECT_NE(p->file.find("/good/"), std::string::npos);
  ASSERT_TRUE(p->d().make_factor);
  EXPECT_TRUE(p->d().schema.Find("position"));
}

TEST(PluginRegistry, RefusesAnotherApiVersionWithBothVersionsAndTheFile) {
  std::string e = ErrorOf({kRoot + "/bad_version"});
  EXPECT_NE(e.find("test_bad_version.so"), std::string::npos) << e;
  EXPECT_NE(e.find("built for API 99"), std::string::npos) << e;
  EXPECT_NE(e.find("supports API " + std::to_string(kPluginApiVersion)), std::string::npos) << e;
}

TEST(PluginRegistry, RefusesALibraryThatIsNotAPlugin) {
  std::string e = ErrorOf({kRoot + "/not_a_plugin"});
  EXPECT_NE(e.find("test_not_a_plugin.so: not a Kestrel plugin"), std::string::npos) << e;
}

// A file the loader refuses: the error says why (the loader's words), not
// Boost's "Bad file descriptor" for every dlopen failure.
TEST(PluginRegistry, AFileTheLoaderRefusesIsNamedWithTheLoadersReason) {
  test::TempDir dir;
  {
    std::ofstream f(dir.File("bogus.so"));
    for (int i = 0; i < 64; ++i) f << "this is not a shared library\n";
  }
  std::string e = ErrorOf({dir.path()});
  EXPECT_NE(e.find("bogus.so: cannot be loaded as a shared library: "), std::string::npos) << e;
  EXPECT_NE(e.find("ELF"), std::string::npos) << e;  // glibc: "invalid ELF header"
  EXPECT_EQ(e.find("Bad file descriptor"), std::string::npos) << e;
}

TEST(PluginRegistry, RefusesTwoPluginsOfOneNameNamingBothFiles) {
  std::string e = ErrorOf({kRoot + "/duplicate", KESTREL_BUNDLED_PLUGIN_DIR});
  EXPECT_NE(e.find("two plugins are named 'position_prior'"), std::string::npos) << e;
  EXPECT_NE(e.find("test_duplicate_position_prior.so"), std::string::npos) << e;
  EXPECT_NE(e.find("plugins/position_prior.so"), std::string::npos) << e;
}

TEST(PluginRegistry, MissingPluginListsSearchPathAndAvailable) {
  PluginRegistry r;
  r.Scan({KESTREL_BUNDLED_PLUGIN_DIR});
  try {
    r.Get("no_such_plugin");
    FAIL();
  } catch (const PluginError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("plugin 'no_such_plugin' not found"), std::string::npos);
    EXPECT_NE(m.find(KESTREL_BUNDLED_PLUGIN_DIR), std::string::npos);
    EXPECT_NE(m.find("position_prior"), std::string::npos);
  }
}

TEST(PluginRegistry, SearchOrderIsPipelineThenEnvironmentThenBundled) {
  setenv("KESTREL_PLUGIN_PATH", "/env/one:/env/two", 1);
  std::vector<std::string> dirs = PluginRegistry::SearchPath({"/pipeline/dir"});
  unsetenv("KESTREL_PLUGIN_PATH");
  ASSERT_EQ(dirs.size(), 4u);
  EXPECT_EQ(dirs[0], "/pipeline/dir");
  EXPECT_EQ(dirs[1], "/env/one");
  EXPECT_EQ(dirs[2], "/env/two");
  EXPECT_EQ(dirs[3], PluginRegistry::BundledPluginDir());
}

// The engine library and the command link no plugin: their dynamic sections
// name no plugin library.
TEST(PluginIsolation, EngineAndCommandHaveNoLinkDependencyOnAnyPlugin) {
  std::vector<std::string> plugin_files;
  for (const auto& e : std::filesystem::directory_iterator(KESTREL_BUNDLED_PLUGIN_DIR))
    plugin_files.push_back(e.path().filename().string());
  ASSERT_GE(plugin_files.size(), 3u);
  for (const std::string bin : {std::string(KESTREL_BIN), std::string(KESTREL_LIB)}) {
    auto r = test::RunCommand("readelf -d '" + bin + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    ASSERT_NE(r.output.find("NEEDED"), std::string::npos);
    for (const auto& f : plugin_files) EXPECT_EQ(r.output.find(f), std::string::npos) << bin << " needs " << f;
    EXPECT_EQ(r.output.find("kestrel/plugins"), std::string::npos);
  }
}

}  // namespace
}  // namespace kestrel
