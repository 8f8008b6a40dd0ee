// The `kestrel` command's subcommands. Each returns the process exit code:
// 0 success, 1 a user error (configuration, data, plugin) or a solver failure,
// 3 a diverged estimate (health checks), 4 an internal error, 5 health
// warnings under --strict.
#pragma once

#include <string>
#include <vector>

namespace kestrel::cli {

constexpr int kExitDiverged = 3;
constexpr int kExitStrict = 5;

struct RunOptions {
  std::string pipeline;
  std::vector<std::string> overrides;
  std::string output_dir;  ///< overrides outputs.dir when set
  bool quiet = false;
  bool strict = false;  ///< health warnings fail the run (exit 5)
};

int Run(const RunOptions& options);
int Validate(const RunOptions& options);
int ListPlugins(const std::string& pipeline, const std::string& describe);
/// Prints (or writes to `output`) the JSON Schema of the DSL with every plugin found.
int WriteSchema(const std::string& pipeline, const std::string& output);
/// Writes docs/plugins/<name>.md for every bundled plugin.
int WritePluginMarkdown(const std::string& dir);

struct SimulateOptions {
  std::string scenario;                ///< scenario YAML file
  std::string output_dir;              ///< -o, passed on
  bool has_seed = false;               ///< --seed given
  long long seed = 0;
  std::vector<std::string> overrides;  ///< --set key.path=value, in order
  bool csv = false;                    ///< adds --set output.csv=true
};

/// Checks the scenario file (kestrel_scenario: 1, simulator:), finds the
/// simulator program and runs it as PROGRAM SCENARIO -o OUT [--seed N]
/// [--set k=v]... [--set output.csv=true], standard streams
/// inherited. Returns its exit status (128 + N when killed by signal N).
int Simulate(const SimulateOptions& options);

}  // namespace kestrel::cli
