// Fuzz target: the YAML pipeline loader with extends and overrides.
// Input: a pipeline file, optionally followed by a line "#--- base" and the
// file it may extend (written as base.yaml beside it), and a line "#--- set"
// and one --set override per line. Checked: loading (LoadPipelineTree: the
// bounds, extends, overrides) and the whole validation (ParsePipeline) give a
// result or a kestrel::Error, within the time and memory libFuzzer allows.
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "pipeline/pipeline.hpp"
#include "plugins/plugin_registry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kestrel;
  std::string text(reinterpret_cast<const char*>(data), size);
  std::string base, sets;
  auto cut = [&text](const std::string& marker, std::string* part) {
    const std::size_t at = text.find(marker);
    if (at == std::string::npos) return;
    *part = text.substr(at + marker.size());
    text.resize(at);
  };
  cut("\n#--- set\n", &sets);
  cut("\n#--- base\n", &base);
  std::vector<std::string> overrides;
  for (std::size_t start = 0; start < sets.size();) {
    std::size_t nl = sets.find('\n', start);
    if (nl == std::string::npos) nl = sets.size();
    if (nl > start) overrides.push_back(sets.substr(start, nl - start));
    start = nl + 1;
  }
  const PluginRegistry& registry = fuzz::Registry();  // outside: the harness's failure is not the input's
  fuzz::WriteFile("base.yaml", base);
  const std::string file = fuzz::WriteFile("pipeline.yaml", text);
  fuzz::ExpectOnlyKestrelErrors([&] {
    const config::Node tree = LoadPipelineTree(file, overrides);
    ParsePipeline(tree, file, registry);
  });
  return 0;
}
