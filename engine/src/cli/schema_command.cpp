#include <iostream>

#include "cli/commands.hpp"
#include "io/atomic_file.hpp"
#include "pipeline/json_schema.hpp"
#include "pipeline/pipeline.hpp"

namespace kestrel::cli {

int WriteSchema(const std::string& pipeline, const std::string& output) {
  std::vector<std::string> paths;
  if (!pipeline.empty()) paths = PipelinePluginPaths(LoadPipelineTree(pipeline, {}));
  PluginRegistry registry;
  registry.Scan(PluginRegistry::SearchPath(paths));
  const std::string text = PipelineJsonSchema(registry).dump(2) + "\n";
  if (output.empty()) std::cout << text;
  else WriteFileAtomically(output, text);
  return 0;
}

}  // namespace kestrel::cli
