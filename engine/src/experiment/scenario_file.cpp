#include "experiment/scenario_file.hpp"

#include <filesystem>

#include "config/validate.hpp"
#include "util/find_program.hpp"

namespace kestrel {
using config::Node;

ScenarioFile LoadScenarioFile(const std::string& file, const std::vector<std::string>& overrides) {
  if (!std::filesystem::exists(file)) throw ConfigError(SourceLocation{file}, "", "scenario file not found");
  ScenarioFile s;
  s.file = file;
  s.tree = config::LoadWithExtends(file);
  DiagnosticSink sink;
  config::ApplyOverrides(s.tree, overrides, sink);
  const std::string version = std::to_string(kScenarioFormatVersion);
  std::int64_t v = 0;
  if (const Node* n = s.tree.Find("kestrel_scenario"); !n) {
    sink.Add(s.tree.where, "kestrel_scenario",
             "missing (a scenario file starts with its format version: kestrel_scenario: " + version + ")");
  } else if (!config::ParseInt(*n, &v) || v != kScenarioFormatVersion) {
    sink.Add(n->where, "kestrel_scenario", "expected the scenario format version " + version + ", found " + n->Describe());
  }
  const Node* sim = s.tree.Find("simulator");
  if (!sim) {
    sink.Add(s.tree.where, "simulator",
             "missing (the simulator program: a name found next to kestrel or on PATH, or a path)");
  } else if (!sim->IsScalar() || sim->scalar.empty()) {
    sink.Add(sim->where, "simulator", "expected the simulator program (a name or a path), found " + sim->Describe());
  }
  sink.ThrowIfAny();
  s.simulator = sim->scalar;
  const std::string program =
      s.simulator.find('/') != std::string::npos ? config::ResolvePath(s.simulator, sim->where) : s.simulator;
  try {
    s.program = FindProgram(program);
  } catch (const Error& e) {
    throw ConfigError(sim->where, "simulator", e.what());
  }
  return s;
}

}  // namespace kestrel
