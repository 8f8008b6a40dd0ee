#include <gtest/gtest.h>

#include <filesystem>

#include "test_support.hpp"

namespace kestrel {
namespace {

TEST(Cli, PluginsListsEveryPluginWithFileVersionRoleAndParameters) {
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " plugins");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* s : {"csv  version 1.0.0  role data_source", "imu_preintegration  version",
                        "role motion_model", "position_prior  version 1.3.0  role factor",
                        "position_prior.so", "sigma  vector[3] or number  [m]  optional  > 0",
                        "lever_arm  vector[3]  [m]  default [0, 0, 0]"})
    EXPECT_NE(r.output.find(s), std::string::npos) << "missing: " << s << "\n" << r.output;
}

TEST(Cli, PluginsSeesKestrelPluginPath) {
  auto r = test::RunCommand("KESTREL_PLUGIN_PATH=" + std::string(KESTREL_TEST_PLUGIN_ROOT) + "/good " +
                            KESTREL_BIN + " plugins");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("test_constant_position"), std::string::npos) << r.output;
}

TEST(Cli, PluginsReportsABadPluginOnThePath) {
  auto r = test::RunCommand("KESTREL_PLUGIN_PATH=" + std::string(KESTREL_TEST_PLUGIN_ROOT) + "/bad_version " +
                            KESTREL_BIN + " plugins");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("test_bad_version.so: wrong plugin API version"), std::string::npos) << r.output;
}

TEST(Cli, DescribeOnePlugin) {
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " plugins --describe imu_preintegration");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("noise"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("gravity"), std::string::npos) << r.output;
  r = test::RunCommand(std::string(KESTREL_BIN) + " plugins --describe nope");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("plugin 'nope' not found"), std::string::npos) << r.output;
}

TEST(Cli, UsageErrorsExitNonZero) {
  EXPECT_NE(test::RunCommand(std::string(KESTREL_BIN)).exit_code, 0);
  EXPECT_NE(test::RunCommand(std::string(KESTREL_BIN) + " run").exit_code, 0);
  auto v = test::RunCommand(std::string(KESTREL_BIN) + " --version");
  EXPECT_EQ(v.exit_code, 0);
}

}  // namespace
}  // namespace kestrel

namespace kestrel {
namespace {

// docs/plugins/*.md are generated from the descriptors; this keeps them true.
TEST(Cli, PluginDocsAreUpToDate) {
  test::TempDir dir;
  auto r = test::RunCommand(std::string(KESTREL_BIN) + " plugins --markdown " + dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    const std::string name = e.path().filename().string();
    const std::string committed = std::string(KESTREL_SOURCE_DIR) + "/docs/plugins/" + name;
    ASSERT_TRUE(std::filesystem::exists(committed)) << committed << " is missing: run kestrel plugins --markdown docs/plugins";
    EXPECT_EQ(test::ReadText(e.path().string()), test::ReadText(committed))
        << committed << " is out of date: run kestrel plugins --markdown docs/plugins";
    ++files;
  }
  EXPECT_GE(files, 7);
}

}  // namespace
}  // namespace kestrel
