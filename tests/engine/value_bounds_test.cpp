// Resource limits on values (issue 12): every rate, window, period, count,
// iteration and thread number of the engine's sections, of every bundled
// plugin and of the simulator's scenario file has an upper bound in its schema (so in docs/pipeline.md and the
// plugin pages, and checked like any bound), so that no value can make a run
// take forever or exhaust memory.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "kestrel/plugin.hpp"
#include "pipeline/pipeline.hpp"
#include "plugins/plugin_registry.hpp"
#include "scenario_spec.hpp"

namespace kestrel {
namespace {

// Names that size work or memory. Durations that only select data (from_s,
// to_s, an outage's end) and sigmas are not in it.
const std::regex kSizing(
    "(^|_)(rate|hz|window|period|count|threads|iterations|epochs|jobs|parallel|max_window_s|window_s|seconds|"
    "max_states|num|size|samples|min_epochs|compare_iterations|max_iterations|max_num_iterations|duration)(_|$)");

void Check(const ParamSchema& schema, const std::string& where, std::vector<std::string>* missing, int* checked) {
  for (const auto& spec : schema.specs()) {
    const std::string key = where + "." + spec.name;
    if (spec.fields) Check(*spec.fields, key, missing, checked);
    if (spec.type != ParamType::kInt && spec.type != ParamType::kDouble) continue;
    if (!std::regex_search(spec.name, kSizing)) continue;
    ++*checked;
    if (!spec.max) missing->push_back(key + " (no upper bound)");
    // A rate's period must be a sane number of nanoseconds too: a lower bound above 0.
    if (std::regex_search(spec.name, std::regex("(^|_)hz$")) && !(spec.min && *spec.min > 0))
      missing->push_back(key + " (a rate with no lower bound above 0)");
  }
}

TEST(ValueBounds, EverySizingNumberHasAnUpperBound) {
  std::vector<std::string> missing;
  int checked = 0;
  Check(SolverSchema(), "estimator.solver", &missing, &checked);
  Check(EstimatorSchema(), "estimator", &missing, &checked);
  Check(InitializationSchema(), "estimator.initialization", &missing, &checked);
  Check(StatesSchema(), "bodies.<b>.states", &missing, &checked);
  Check(OutputsSchema(), "outputs", &missing, &checked);
  Check(GateSchema(), "factors.<f>.gate", &missing, &checked);
  Check(RobustSchema(), "factors.<f>.robust", &missing, &checked);
  Check(sim::ScenarioSchema(), "scenario", &missing, &checked);
  PluginRegistry registry;
  registry.Scan({KESTREL_BUNDLED_PLUGIN_DIR});
  ASSERT_GT(registry.All().size(), 10u);
  for (const auto* p : registry.All()) Check(p->d().schema, "plugin " + p->d().name, &missing, &checked);
  EXPECT_GT(checked, 15) << "the names matched too few numbers to mean anything";
  RecordProperty("checked", checked);
  std::string list;
  for (const auto& m : missing) list += "\n  " + m;
  EXPECT_TRUE(missing.empty()) << missing.size() << " numbers without their bounds:" << list;
}

}  // namespace
}  // namespace kestrel
