// Sweeps in experiment files: the grid's order and values (lists, linear and
// log ranges), the variants' names and overrides, scenario keys, and every
// mistake reported with its file, line and key.
#include <gtest/gtest.h>

#include <filesystem>

#include "experiment/experiment_config.hpp"
#include "test_support.hpp"

namespace kestrel {
namespace {

std::string Head(const std::string& data) {
  return "kestrel_experiment: 1\n"
         "name: sweeps\n"
         "pipeline: " + std::string(KESTREL_SOURCE_DIR) + "/configs/study/uav_ugv.yaml\n" + data +
         "seeds: [1, 2]\n";
}
const std::string kScenarioFile =
    "scenario: {file: " + std::string(KESTREL_SOURCE_DIR) + "/configs/scenarios/uav_ugv.yaml}\n";

ExperimentConfig Load(const test::TempDir& dir, const std::string& body, const std::string& data = kScenarioFile) {
  test::WriteText(dir.File("exp.yaml"), Head(data) + body);
  return LoadExperiment(dir.File("exp.yaml"));
}

std::string Errors(const test::TempDir& dir, const std::string& body, const std::string& data = kScenarioFile) {
  try {
    Load(dir, body, data);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const config::Node* At(const config::Node& n, const std::string& a, const std::string& b) {
  const config::Node* x = n.Find(a);
  return x ? x->Find(b) : nullptr;
}

TEST(Sweep, ExpandsTheGridAfterTheHandWrittenVariants) {
  test::TempDir dir;
  const ExperimentConfig e = Load(dir,
                                  "variants:\n"
                                  "  base: {set: {factors.altimeter.enabled: true}}\n"
                                  "sweep:\n"
                                  "  hover:\n"
                                  "    base: base\n"
                                  "    set: {factors.hover.enabled: true}\n"
                                  "    grid:\n"
                                  "      factors.hover.sigma: {from: 0.005, to: 0.2, count: 4, log: true}\n"
                                  "      estimator.type: [batch, fixed_lag]\n");
  ASSERT_EQ(e.variants.size(), 1u + 4 * 2);
  EXPECT_EQ(e.variants[0].name, "base");
  // First axis outermost; log spacing 0.005 * 40^(k/3), six significant digits.
  const char* sigma[] = {"0.005", "0.0170998", "0.0584804", "0.2"};
  for (int k = 0; k < 4; ++k)
    for (int t = 0; t < 2; ++t) {
      const ExperimentVariant& v = e.variants[1 + 2 * k + t];
      const std::string type = t ? "fixed_lag" : "batch";
      EXPECT_EQ(v.name, std::string("hover-sigma=") + sigma[k] + "-type=" + type);
      EXPECT_EQ(v.sweep, "hover");
      ASSERT_EQ(v.sweep_values.size(), 2u);
      EXPECT_EQ(v.sweep_values[0], sigma[k]);
      const config::Node* hover = v.overrides.Find("factors")->Find("hover");
      ASSERT_NE(hover, nullptr);
      EXPECT_EQ(hover->Find("sigma")->scalar, sigma[k]);
      EXPECT_EQ(hover->Find("enabled")->scalar, "true");
      EXPECT_EQ(At(*v.overrides.Find("factors"), "altimeter", "enabled")->scalar, "true");  // from base
      EXPECT_EQ(v.overrides.Find("estimator")->Find("type")->scalar, type);
      EXPECT_TRUE(v.scenario_sets.empty());
      EXPECT_EQ(v.data_tag, "");
    }
  ASSERT_EQ(e.sweeps.size(), 1u);
  EXPECT_TRUE(e.sweeps[0].axes[0].log);
  EXPECT_TRUE(e.sweeps[0].axes[0].numeric);
  EXPECT_FALSE(e.sweeps[0].axes[1].numeric);
}

TEST(Sweep, LinearRangesAndLabelsThatTellKeysApart) {
  test::TempDir dir;
  const ExperimentConfig e = Load(dir,
                                  "variants: {plain: {}}\n"
                                  "sweep:\n"
                                  "  noise:\n"
                                  "    grid:\n"
                                  "      factors.uwb.sigma: {from: 0.1, to: 0.3, step: 0.1}\n"
                                  "      factors.lidar.sigma: {from: 0, to: 1, count: 3}\n");
  ASSERT_EQ(e.variants.size(), 1u + 3 * 3);
  EXPECT_EQ(e.variants[1].name, "noise-uwb.sigma=0.1-lidar.sigma=0");
  EXPECT_EQ(e.variants[2].name, "noise-uwb.sigma=0.1-lidar.sigma=0.5");
  EXPECT_EQ(e.variants[9].name, "noise-uwb.sigma=0.3-lidar.sigma=1");  // 0.1 + 2 * 0.1 reaches 0.3
}

TEST(Sweep, ScenarioKeysGiveTheVariantItsOwnData) {
  test::TempDir dir;
  const ExperimentConfig e = Load(dir,
                                  "variants:\n"
                                  "  plain: {}\n"
                                  "  slow_lidar: {set: {scenario.lidar.rate_hz: 2}}\n"
                                  "sweep:\n"
                                  "  rate:\n"
                                  "    grid: {scenario.lidar.rate_hz: [5, 10], factors.lidar.sigma: [0.1]}\n");
  ASSERT_EQ(e.variants.size(), 4u);
  EXPECT_TRUE(e.variants[0].scenario_sets.empty());
  ASSERT_EQ(e.variants[1].scenario_sets, std::vector<std::string>{"lidar.rate_hz=2"});
  EXPECT_EQ(e.variants[1].data_tag, "lidar.rate_hz=2");
  EXPECT_EQ(e.variants[1].overrides.Find("scenario"), nullptr);  // not a pipeline key
  EXPECT_EQ(e.variants[2].name, "rate-rate_hz=5-sigma=0.1");
  EXPECT_EQ(e.variants[3].data_tag, "lidar.rate_hz=10");
}

TEST(Sweep, EveryMistakeNamesItsLineAndKey) {
  test::TempDir dir;
  const std::string errors = Errors(dir,
                                    "variants: {plain: {}}\n"
                                    "sweep:\n"
                                    "  a:\n"
                                    "    base: plane\n"                                       // line 9
                                    "    grid:\n"
                                    "      factors.hover.sigma: {from: 0.1, to: 0.2}\n"      // line 11: no step/count
                                    "      factors.uwb.sigma: {from: -1, to: 1, count: 3, log: true}\n"
                                    "      factors.lidar.sigma: {from: 0, to: 1, count: 0}\n"
                                    "      factors.x.y: {from: 0, to: 1e9, step: 1}\n"
                                    "      factors.z.w: []\n"
                                    "  b: {grid: {factors.hover.sigma: [1]}, colour: red}\n"
                                    "compare: {baseline: nobody}\n");
  for (const char* want : {"exp.yaml:9:11: sweep.a.base: no variant 'plane' among the variants (did you mean 'plain'?)",
                           "exp.yaml:11:28: sweep.a.grid.factors.hover.sigma: give either step",
                           "sweep.a.grid.factors.uwb.sigma: a log range needs from > 0 and to > 0",
                           "sweep.a.grid.factors.lidar.sigma.count: expected a number of values from 1 to 1000",
                           "sweep.a.grid.factors.x.y.step: gives 1e+09 values; at most 1000",
                           "sweep.a.grid.factors.z.w: expected at least one value",
                           "sweep.b.colour: unknown key",
                           "compare.baseline: no variant 'nobody'"})
    EXPECT_NE(errors.find(want), std::string::npos) << want << "\n" << errors;
}

TEST(Sweep, BoundsAndNameClashes) {
  test::TempDir dir;
  std::string errors = Errors(dir,
                              "variants: {plain: {}}\n"
                              "sweep:\n"
                              "  big: {grid: {a.b: {from: 1, to: 1000, step: 1}, c.d: {from: 1, to: 1000, step: 1}}}\n");
  EXPECT_NE(errors.find("sweep.big: expands to more than 10000 variants"), std::string::npos) << errors;
  errors = Errors(dir,
                  "variants: {s-b=1: {}}\n"
                  "sweep:\n"
                  "  s: {grid: {a.b: [1, 2]}}\n");
  EXPECT_NE(errors.find("variant 's-b=1' is named twice"), std::string::npos) << errors;
  // Scenario keys need a scenario file to go to.
  errors = Errors(dir, "variants: {plain: {set: {scenario.duration: 10}}}\n",
                  "scenario: {program: kestrel-uav-ugv-sim}\n");
  EXPECT_NE(errors.find("they need scenario: {file: SCENARIO.yaml}"), std::string::npos) << errors;
}

TEST(ExperimentFile, BackendAndSlurmSettings) {
  test::TempDir dir;
  const ExperimentConfig e =
      Load(dir, "variants: {plain: {}}\nbackend: slurm\n"
                "slurm: {partition: short, time: \"01:30:00\", mem: 4G, cpus: 2, max_parallel: 50, extra: [--qos=low]}\n"
                "compare: {baseline: plain, confidence: 0.9}\n");
  EXPECT_EQ(e.backend, "slurm");
  EXPECT_EQ(e.slurm.partition, "short");
  EXPECT_EQ(e.slurm.time, "01:30:00");
  EXPECT_EQ(e.slurm.mem, "4G");
  EXPECT_EQ(e.slurm.cpus, 2);
  EXPECT_EQ(e.slurm.max_parallel, 50);
  EXPECT_EQ(e.slurm.extra, std::vector<std::string>{"--qos=low"});
  EXPECT_EQ(e.baselines, std::vector<std::string>{"plain"});
  EXPECT_DOUBLE_EQ(e.confidence, 0.9);
  const ExperimentConfig two = Load(dir, "variants: {a: {}, b: {}, c: {}}\ncompare: {baseline: [c, a, c]}\n");
  EXPECT_EQ(two.baselines, (std::vector<std::string>{"c", "a"}));
  const std::string errors =
      Errors(dir, "variants: {plain: {}}\nbackend: cloud\n"
                  "slurm: {time: soon, mem: lots, cpus: 0, max_parallel: -2, extra: [qos], partition: \"a b\"}\n"
                  "compare: {baseline: plain, confidence: 95}\n");
  for (const char* want : {"backend: expected local or slurm", "slurm.time: expected a time limit",
                           "slurm.mem: expected memory per task", "slurm.cpus: expected a whole number from 1",
                           "slurm.max_parallel: expected a whole number from 1", "slurm.extra: expected an sbatch option",
                           "slurm.partition: expected a partition name", "compare.confidence: expected a level between 0 and 1"})
    EXPECT_NE(errors.find(want), std::string::npos) << want << "\n" << errors;
}

TEST(Sweep, RangesLandOnZeroAndDuplicatesAreRefused) {
  test::TempDir dir;
  const ExperimentConfig e = Load(dir, "variants: {plain: {}}\nsweep:\n  s: {grid: {a.b: {from: -0.3, to: 0.3, step: 0.1}}}\n");
  ASSERT_EQ(e.variants.size(), 8u);
  EXPECT_EQ(e.variants[4].name, "s-b=0");  // not 5.55112e-17
  std::string errors = Errors(dir, "variants: {plain: {}}\nsweep:\n  s: {grid: {a.b: {from: 1, to: 1, count: 3}}}\n");
  EXPECT_NE(errors.find("sweep.s.grid.a.b: gives the value 1 twice"), std::string::npos) << errors;
  errors = Errors(dir, "variants: {plain: {}}\nsweep:\n  s: {grid: {a.b: [x, y, x]}}\n");
  EXPECT_NE(errors.find("the value 'x' is given twice"), std::string::npos) << errors;
  errors = Errors(dir, "variants: {\"a,b\": {}}\n");
  EXPECT_NE(errors.find("a variant name must be usable as a folder name and a CSV field"), std::string::npos) << errors;
  // Values with characters a name cannot hold, and scenario sets whose folder names would collide.
  const ExperimentConfig t = Load(dir, "variants: {plain: {}}\nsweep:\n  s: {grid: {scenario.wind.profile: [\"gust strong\", gust_strong, \"a,b\"]}}\n");
  ASSERT_EQ(t.variants.size(), 4u);
  EXPECT_EQ(t.variants[3].name, "s-profile=a;b");
  EXPECT_NE(t.variants[1].data_tag, t.variants[2].data_tag);
  EXPECT_EQ(t.variants[2].data_tag, "wind.profile=gust_strong");  // safe as written: readable, no hash
  EXPECT_NE(t.variants[1].data_tag.find("~"), std::string::npos) << t.variants[1].data_tag;
}

// Every experiment file shipped in configs/ loads (the hover sweep expands to its six points).
TEST(ExperimentFile, EveryShippedExperimentLoads) {
  int files = 0;
  for (const auto& f : std::filesystem::recursive_directory_iterator(std::string(KESTREL_SOURCE_DIR) + "/configs")) {
    if (f.path().extension() != ".yaml" || test::ReadText(f.path()).find("\nkestrel_experiment:") == std::string::npos)
      continue;
    ++files;
    EXPECT_NO_THROW(LoadExperiment(f.path().string())) << f.path();
  }
  EXPECT_GE(files, 2);
  const ExperimentConfig e = LoadExperiment(std::string(KESTREL_SOURCE_DIR) + "/configs/paper/hover_sweep.yaml");
  ASSERT_EQ(e.variants.size(), 7u);
  EXPECT_EQ(e.variants[1].name, "hover-sigma=0.005");
  EXPECT_EQ(e.variants[6].name, "hover-sigma=0.2");
  EXPECT_EQ(e.baselines, std::vector<std::string>{"uwb_alt"});
}

}  // namespace
}  // namespace kestrel
