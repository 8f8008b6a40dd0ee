#include <gtest/gtest.h>

#include "config/validate.hpp"

namespace kestrel::config {
namespace {

ParamSchema Schema() {
  ParamSchema s;
  s.Double("sigma", "m", "standard deviation").Min(0, false);
  s.Vector("lever_arm", 3, "m", "lever arm").Default({0, 0, 0});
  s.Vector("sigmas", 3, "m", "per axis").Broadcast().Default(1.0);
  s.Enum("frame", {"world", "body"}, "frame").Default("world");
  s.Int("count", "", "a count").Default(3).Min(1);
  s.Bool("flag", "a flag").Default(false);
  ParamSchema inner;
  inner.Double("accel", "m/s^2/sqrt(Hz)", "noise").Default(0.02).Min(0, false);
  s.Struct("noise", inner, "noise densities");
  return s;
}

std::vector<std::string> Messages(const DiagnosticSink& sink) {
  std::vector<std::string> m;
  for (const auto& d : sink.diagnostics()) m.push_back(d.ToString());
  return m;
}

TEST(Validate, FillsDefaultsAndReadsValues) {
  Node n = ParseYaml("sigma: 0.5\nsigmas: 0.2\nnoise: {accel: 0.03}\n", "p.yaml");
  DiagnosticSink sink;
  Params p = Validate(n, Schema(), "factors.x", sink);
  ASSERT_TRUE(sink.empty()) << Messages(sink)[0];
  EXPECT_DOUBLE_EQ(p.Double("sigma"), 0.5);
  EXPECT_EQ(p.Vector3("sigmas"), Eigen::Vector3d(0.2, 0.2, 0.2));
  EXPECT_EQ(p.Vector3("lever_arm"), Eigen::Vector3d::Zero());
  EXPECT_EQ(p.String("frame"), "world");
  EXPECT_EQ(p.Int("count"), 3);
  EXPECT_DOUBLE_EQ(p.Struct("noise").Double("accel"), 0.03);
  EXPECT_EQ(p.KeyPath("sigma"), "factors.x.sigma");
  EXPECT_EQ(p.Where("sigma").ToString(), "p.yaml:1:8");
}

TEST(Validate, ReportsEveryErrorAtOnceWithPositions) {
  Node n = ParseYaml(
      "sigma: -1\n"
      "lever_arm: [1, 2]\n"
      "frame: wrold\n"
      "count: 2.5\n"
      "flag: yes please\n"
      "sigmaa: 3\n"
      "noise: {accel: abc}\n",
      "p.yaml");
  DiagnosticSink sink;
  Validate(n, Schema(), "factors.lidar", sink);
  std::vector<std::string> m = Messages(sink);
  ASSERT_EQ(m.size(), 7u);
  auto has = [&](const std::string& s) {
    for (const auto& x : m)
      if (x.find(s) != std::string::npos) return true;
    ADD_FAILURE() << "no message contains: " << s;
    return false;
  };
  has("p.yaml:6:1: factors.lidar.sigmaa: unknown key (did you mean 'sigma'?)");
  has("p.yaml:1:8: factors.lidar.sigma: expected a number > 0, found -1");
  has("p.yaml:2:12: factors.lidar.lever_arm: expected 3 numbers (m), found a list of 2");
  has("p.yaml:3:8: factors.lidar.frame: expected one of world, body, found 'wrold' (did you mean 'world'?)");
  has("p.yaml:4:8: factors.lidar.count: expected an integer, found '2.5'");
  has("p.yaml:5:7: factors.lidar.flag: expected true or false, found 'yes please'");
  has("p.yaml:7:16: factors.lidar.noise.accel: expected a finite number (m/s^2/sqrt(Hz)), found 'abc'");
}

TEST(Validate, MissingRequiredParameterNamesTheMapping) {
  Node n = ParseYaml("plugin: x\n", "p.yaml");
  DiagnosticSink sink;
  Validate(n, Schema(), "factors.lidar", sink, {"plugin"});
  ASSERT_EQ(sink.diagnostics().size(), 1u);
  EXPECT_EQ(Messages(sink)[0],
            "p.yaml:1:1: factors.lidar.sigma: required double is missing (m): standard deviation");
}

TEST(Validate, RejectsNonFiniteNumbers) {
  Node n = ParseYaml("sigma: .nan\nsigmas: [1, .inf, 2]\n", "p.yaml");
  DiagnosticSink sink;
  Validate(n, Schema(), "f", sink);
  EXPECT_EQ(sink.diagnostics().size(), 2u);
}

TEST(Validate, QuotedNumberIsAString) {
  Node n = ParseYaml("sigma: \"0.5\"\n", "p.yaml");
  DiagnosticSink sink;
  Validate(n, Schema(), "f", sink);
  EXPECT_EQ(sink.diagnostics().size(), 1u);
}

TEST(DidYouMean, OnlySuggestsCloseNames) {
  EXPECT_EQ(DidYouMean("sigam", {"sigma", "topic"}), " (did you mean 'sigma'?)");
  EXPECT_EQ(DidYouMean("zzzzzz", {"sigma", "topic"}), "");
}

}  // namespace
}  // namespace kestrel::config
