// The batch's two starts (initialization.compare_predict) and what the
// health check says of them.
#include <gtest/gtest.h>

#include "config/config_node.hpp"
#include "config/validate.hpp"
#include "estimation/solution_health.hpp"
#include "pipeline/pipeline.hpp"

namespace kestrel {
namespace {

SolutionHealth Health() {
  config::Node n = config::ParseYaml("{}", "health.yaml");
  DiagnosticSink sink;
  Params limits = config::Validate(n, HealthSchema(), "estimator.health", sink);
  EXPECT_TRUE(sink.empty());
  return SolutionHealth(limits, {});
}

bool Warns(const SolutionHealth& h) {
  for (const auto& f : h.findings())
    if (f.check == "start_dependence") return true;
  return false;
}

TEST(StartDependence, TwoPlausibleMinimaMoreThanOnePercentApartAreAWarning) {
  SolutionHealth h = Health();
  // chi2 = 2 cost: 2000 and 2400 over a redundancy of 2000 both fit (1.0, 1.2).
  h.CheckStartDependence(1000.0, 1200.0, 2000);
  EXPECT_TRUE(Warns(h));
  EXPECT_NE(h.findings().at(0).message.find("20.0 % apart"), std::string::npos) << h.findings().at(0).message;
}

TEST(StartDependence, WithinOnePercentIsNot) {
  SolutionHealth h = Health();
  h.CheckStartDependence(1000.0, 1009.0, 2000);
  EXPECT_FALSE(Warns(h));
}

TEST(StartDependence, AStartThatFailedIsNotAnotherMinimum) {
  SolutionHealth h = Health();
  // Dead reckoning over the study's 150 s ends near 1e11: chi2/redundancy 1e8.
  h.CheckStartDependence(1.1e4, 1.0e11, 20000);
  EXPECT_FALSE(Warns(h));
  // Just past the fit limit (3): failed; just inside it: a minimum.
  SolutionHealth past = Health(), inside = Health();
  past.CheckStartDependence(1000.0, 3100.0, 2000);
  inside.CheckStartDependence(1000.0, 2900.0, 2000);
  EXPECT_FALSE(Warns(past));
  EXPECT_TRUE(Warns(inside));
}

}  // namespace
}  // namespace kestrel
