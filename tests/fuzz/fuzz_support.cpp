#include "fuzz_support.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "config/config_node.hpp"
#include "config/validate.hpp"
#include "kestrel/data_source.hpp"
#include "kestrel/plugin.hpp"
#include "plugins/plugin_registry.hpp"

namespace kestrel::fuzz {
namespace fs = std::filesystem;

namespace {
struct Folder {
  std::string path;
  Folder() {
    std::string tmpl = (fs::temp_directory_path() / "kestrel-fuzz-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) std::abort();
    path = tmpl;
  }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};
}  // namespace

const std::string& WorkDir() {
  static Folder folder;
  return folder.path;
}

std::string WriteFile(const std::string& name, std::string_view bytes) {
  const std::string path = WorkDir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

std::pair<std::string_view, std::string_view> SplitFirstLine(const std::uint8_t* data, std::size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const std::size_t nl = all.find('\n');
  if (nl == std::string_view::npos) return {all, {}};
  return {all.substr(0, nl), all.substr(nl + 1)};
}

const PluginRegistry& Registry() {
  // The harness's own set-up: a failure here is not an input's, so it aborts
  // (caught as an Error it would make every input pass).
  static PluginRegistry* registry = [] {
    auto* r = new PluginRegistry();
    try {
      r->Scan({PluginRegistry::BundledPluginDir()});
    } catch (const std::exception& e) {
      std::fprintf(stderr, "fuzz harness: cannot load the bundled plugins: %s\n", e.what());
      std::abort();
    }
    if (r->All().size() < 10) {
      std::fprintf(stderr, "fuzz harness: only %zu plugins in %s\n", r->All().size(),
                   PluginRegistry::BundledPluginDir().c_str());
      std::abort();
    }
    return r;
  }();
  return *registry;
}

long ReadAllFromSource(const std::string& source_plugin, const std::string& section_yaml) {
  const config::Node section = config::ParseYaml(section_yaml, WorkDir() + "/pipeline.yaml");
  if (!section.IsMap()) throw ConfigError(section.where, "data", "fuzz: the data section is not a mapping");
  const LoadedPlugin* found = Registry().Find(source_plugin);
  if (!found) {
    std::fprintf(stderr, "fuzz harness: no data source plugin '%s'\n", source_plugin.c_str());
    std::abort();
  }
  const LoadedPlugin& plugin = *found;
  DiagnosticSink sink;
  SourceSetup setup{config::Validate(section, plugin.d().schema, "data", sink, {"source"})};
  sink.ThrowIfAny();
  auto source = plugin.d().make_source(setup);
  long n = 0;
  while (source->Next()) ++n;
  source->Topics();
  source->Dropped();
  return n;
}

}  // namespace kestrel::fuzz
