// kestrel-uav-ugv-sim: the study's experiment (docs/study.md) re-created as a
// seeded simulation (docs/simulator.md): a UAV taking off from a ground robot
// (UGV) and following it ~2 m above its figure-of-eight with position-hold
// hovers, and every sensor of the study. Usually run through
//   kestrel simulate SCENARIO.yaml -o OUT [--seed N] [--set key=value]...
// which calls
//   kestrel-uav-ugv-sim SCENARIO.yaml -o OUT [--seed N] [--set key=value]...
// (SCENARIO may be left out: the defaults are the study's set-up). Writes
// OUT/uav_ugv.bag (ROS1, standard messages), OUT/uav_ugv_ros2/ (ROS 2, output.rosbag2)
// and/or the CSV layout, the resolved
// scenario (OUT/scenario.yaml: rerunning it gives the same data) and
// OUT/simulation.json (counts and statistics of the realisation).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "bag2_writer.hpp"
#include "bag_writer.hpp"
#include "csv_writer.hpp"
#include "io/atomic_file.hpp"
#include "kestrel/error.hpp"
#include "kestrel/params_file.hpp"
#include "scenario_spec.hpp"
#include "sensor_models.hpp"

namespace {

using namespace kestrel;

/// The validated values as YAML, in schema order.
void EmitYaml(const Params& p, const ParamSchema& schema, int indent, std::ostringstream& out) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  for (const ParamSpec& spec : schema.specs()) {
    if (!p.Has(spec.name)) continue;
    const ParamValue& v = p.Value(spec.name);
    out << pad << spec.name << ":";
    switch (v.type) {
      case ParamType::kBool: out << " " << (v.b ? "true" : "false") << "\n"; break;
      case ParamType::kInt: out << " " << v.i << "\n"; break;
      case ParamType::kDouble: out << " " << sim::ShortestDecimal(v.d) << "\n"; break;
      case ParamType::kVector: {
        out << " [";
        for (std::size_t i = 0; i < v.vec.size(); ++i) out << (i ? ", " : "") << sim::ShortestDecimal(v.vec[i]);
        out << "]\n";
        break;
      }
      case ParamType::kStruct:
        out << "\n";
        EmitYaml(*v.sub, spec.fields ? *spec.fields : ParamSchema{}, indent + 2, out);
        break;
      default: out << " \"" << v.s << "\"\n";
    }
  }
}

std::string Json(const sim::SimData& data, const sim::ScenarioSpec& sp) {
  std::ostringstream j;
  j << "{\n  \"simulator\": \"kestrel-uav-ugv-sim\",\n  \"seed\": " << sp.seed
    << ",\n  \"duration_s\": " << sim::ShortestDecimal(sp.duration) << ",\n  \"streams\": {";
  for (std::size_t i = 0; i < data.streams.size(); ++i)
    j << (i ? ",\n" : "\n") << "    \"" << data.streams[i].name << "\": {\"topic\": \"" << data.streams[i].topic
      << "\", \"samples\": " << data.streams[i].stamps.size() << "}";
  j << "\n  },\n  \"facts\": {";
  for (std::size_t i = 0; i < data.facts.size(); ++i)
    j << (i ? ",\n" : "\n") << "    \"" << data.facts[i].first << "\": " << sim::ShortestDecimal(data.facts[i].second);
  j << "\n  }\n}\n";
  return j.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulate the study's UAV + UGV experiment (docs/simulator.md)"};
  std::string scenario, out;
  std::vector<std::string> sets;
  long seed = -1;
  bool markdown = false;
  app.add_option("scenario", scenario, "scenario YAML (default: the built-in study set-up)");
  app.add_option("-o,--output", out, "output folder");
  app.add_option("--seed", seed, "random seed (overrides the scenario's seed)")->check(CLI::NonNegativeNumber);
  app.add_option("--set", sets, "override a scenario value, key.path=value (repeatable)");
  app.add_flag("--markdown", markdown, "print the scenario reference (Markdown) and exit");
  CLI11_PARSE(app, argc, argv);

  const ParamSchema schema = sim::ScenarioSchema();
  if (markdown) {
    std::cout << ParamsMarkdown(schema);
    return 0;
  }
  if (out.empty()) {
    std::cerr << "kestrel-uav-ugv-sim: -o OUT is required\n";
    return 2;
  }
  try {
    if (seed >= 0) sets.push_back("seed=" + std::to_string(seed));
    const Params params = LoadParamsFile(scenario, schema, sets, {"kestrel_scenario", "simulator"});
    const sim::ScenarioSpec spec = sim::ToSpec(params);
    if (spec.output.bag && !sim::BagSupported())
      params.Struct("output").Fail("bag", "this kestrel-uav-ugv-sim was built without ROS bag support "
                                          "(install librosbag-storage-dev, see scripts/install-deps.sh, "
                                          "and rebuild), or set output.bag=false output.csv=true");
    const sim::SimData data = sim::Simulate(spec);

    EnsureDirectory(out);
    std::ostringstream yaml;
    yaml << "# Resolved scenario of this data set: kestrel simulate " << out << "/scenario.yaml -o DIR\n"
         << "kestrel_scenario: 1\nsimulator: kestrel-uav-ugv-sim\n";
    EmitYaml(params, schema, 0, yaml);
    WriteFileAtomically(out + "/scenario.yaml", yaml.str());
    if (spec.output.csv) sim::WriteCsv(data, out);
    if (spec.output.bag) sim::WriteBag(data, out + "/" + spec.output.bag_name);
    if (spec.output.rosbag2) sim::WriteBag2(data, out + "/" + spec.output.rosbag2_name, spec.output.rosbag2_storage,
                                            spec.output.rosbag2_compression);
    WriteFileAtomically(out + "/simulation.json", Json(data, spec));

    std::cout << "wrote " << sim::ShortestDecimal(spec.duration) << " s (seed " << spec.seed << ") to " << out << ":";
    if (spec.output.bag) std::cout << " " << spec.output.bag_name;
    if (spec.output.rosbag2)
      std::cout << (spec.output.bag ? " +" : "") << " " << spec.output.rosbag2_name << "/ (ROS 2, "
                << spec.output.rosbag2_storage << ")";
    if (spec.output.csv) std::cout << (spec.output.bag || spec.output.rosbag2 ? " +" : "") << " CSV";
    std::cout << "\n ";
    for (const auto& s : data.streams) std::cout << " " << s.name << " " << s.stamps.size();
    std::cout << "\n ";
    for (const auto& f : data.facts) std::cout << " " << f.first << " " << sim::ShortestDecimal(f.second);
    std::cout << "\n";
    for (const auto& s : data.streams)
      if (s.stamps.empty())
        std::cerr << "kestrel-uav-ugv-sim: warning: stream '" << s.name << "' (" << s.topic
                  << ") has no samples in this realisation (e.g. the UAV never entered the LiDAR's view); "
                     "a pipeline reading it will refuse the empty stream\n";
  } catch (const ConfigError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "kestrel-uav-ugv-sim: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
