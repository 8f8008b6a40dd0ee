#include <iostream>

#include "cli/commands.hpp"
#include "pipeline/pipeline.hpp"
#include "plugins/plugin_registry.hpp"

namespace kestrel::cli {

namespace {
void PrintSchema(const ParamSchema& schema, const std::string& indent) {
  for (const auto& s : schema.specs()) {
    std::cout << indent << s.name << "  " << s.TypeString();
    if (!s.unit.empty()) std::cout << "  [" << s.unit << "]";
    if (s.default_value) std::cout << "  default " << s.DefaultString();
    else if (s.Required()) std::cout << "  required";
    else std::cout << "  optional";
    if (s.min) std::cout << "  " << (s.min_inclusive ? ">= " : "> ") << *s.min;
    if (s.max) std::cout << "  " << (s.max_inclusive ? "<= " : "< ") << *s.max;
    std::cout << "\n" << indent << "    " << s.doc << "\n";
    if (s.fields) PrintSchema(*s.fields, indent + "    ");
  }
}
}  // namespace

int ListPlugins(const std::string& pipeline, const std::string& describe) {
  std::vector<std::string> paths;
  if (!pipeline.empty()) paths = PipelinePluginPaths(LoadPipelineTree(pipeline, {}));
  PluginRegistry registry;
  registry.Scan(PluginRegistry::SearchPath(paths));
  if (!describe.empty()) {
    const LoadedPlugin& p = registry.Get(describe);
    std::cout << p.d().name << " " << p.d().version << " (" << PluginRoleName(p.d().role) << ")\n";
    std::cout << "  " << p.d().summary << "\n  file: " << p.file << "\n";
    if (!p.d().accepted_types.empty()) {
      std::cout << "  accepts:";
      for (const auto& t : p.d().accepted_types) std::cout << " " << t;
      std::cout << "\n";
    }
    std::cout << "  parameters:\n";
    PrintSchema(p.d().schema, "    ");
    return 0;
  }
  std::cout << "search path:\n";
  for (const auto& d : registry.searched()) std::cout << "  " << d << "\n";
  for (const LoadedPlugin* p : registry.All()) {
    const PluginDescriptor& d = p->d();
    std::cout << "\n" << d.name << "  version " << d.version << "  role " << PluginRoleName(d.role)
              << "  API " << d.api_version << "\n  " << d.summary << "\n  file: " << p->file << "\n";
    if (!d.accepted_types.empty()) {
      std::cout << "  accepts:";
      for (const auto& t : d.accepted_types) std::cout << " " << t;
      std::cout << "\n";
    }
    std::cout << "  parameters:\n";
    PrintSchema(d.schema, "    ");
  }
  return 0;
}

}  // namespace kestrel::cli
