#include "open_source.hpp"

#include "config/validate.hpp"
#include "test_support.hpp"

namespace kestrel::test {

std::unique_ptr<DataSource> OpenSource(const PluginRegistry& registry, const std::string& plugin,
                                       const std::string& yaml_file, const std::string& yaml) {
  WriteText(yaml_file, yaml);
  config::Node n = config::LoadYamlFile(yaml_file);
  const PluginDescriptor& d = registry.Get(plugin).d();
  DiagnosticSink sink;
  Params p = config::Validate(n, d.schema, "data", sink, {"source"});
  sink.ThrowIfAny();
  return d.make_source(SourceSetup{p});
}

}  // namespace kestrel::test
