// The `kestrel` command's subcommands. Each returns the process exit code:
// 0 success, 1 a user error (configuration, data, plugin), 3 a solver failure.
#pragma once

#include <string>
#include <vector>

namespace kestrel::cli {

struct RunOptions {
  std::string pipeline;
  std::vector<std::string> overrides;
  std::string output_dir;  ///< overrides outputs.dir when set
  bool quiet = false;
};

int Run(const RunOptions& options);
int Validate(const RunOptions& options);
int ListPlugins(const std::string& pipeline, const std::string& describe);
/// Prints (or writes to `output`) the JSON Schema of the DSL with every plugin found.
int WriteSchema(const std::string& pipeline, const std::string& output);
/// Writes docs/plugins/<name>.md for every bundled plugin.
int WritePluginMarkdown(const std::string& dir);

}  // namespace kestrel::cli
