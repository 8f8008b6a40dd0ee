// Finds, loads and checks plugins. Search order: the pipeline's
// plugin_paths, then $KESTREL_PLUGIN_PATH (colon-separated), then the bundled
// plugin folder next to the engine library (<prefix>/lib/kestrel/plugins). Every
// shared library (*.so) in those folders must be a Kestrel plugin.
//
// Loaded libraries stay loaded for the life of the process (never unloaded):
// plugin-made objects, exceptions and vtables stay valid whatever the
// destruction order. Sessions still destroy plugin objects before the registry.
#pragma once

#include <boost/dll/shared_library.hpp>
#include <memory>
#include <string>
#include <vector>

#include "kestrel/plugin.hpp"

namespace kestrel {

struct LoadedPlugin {
  std::string file;  ///< absolute path of the library
  const PluginDescriptor* descriptor = nullptr;
  const PluginDescriptor& d() const { return *descriptor; }
};

class PluginRegistry {
 public:
  PluginRegistry() = default;
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  /// Scans `dirs` in order (missing folders are noted, not errors). Throws
  /// PluginError listing every library that is not a usable plugin (wrong API
  /// version, no Kestrel symbols, cannot be loaded) and every name defined twice.
  void Scan(const std::vector<std::string>& dirs);

  /// Loads one library file (used by Scan; public for tests).
  const LoadedPlugin& Load(const std::string& file);

  /// nullptr when absent.
  const LoadedPlugin* Find(const std::string& name) const;
  /// Throws PluginError: not found, with what was searched and what exists.
  const LoadedPlugin& Get(const std::string& name) const;

  std::vector<const LoadedPlugin*> All() const;
  const std::vector<std::string>& searched() const { return searched_; }

  /// The folder of the bundled plugins, beside the engine library:
  /// <libdir>/kestrel/plugins (build tree and install tree alike).
  static std::string BundledPluginDir();
  /// plugin_paths, then KESTREL_PLUGIN_PATH, then BundledPluginDir().
  static std::vector<std::string> SearchPath(const std::vector<std::string>& pipeline_paths);

 private:
  std::vector<std::string> searched_;
  std::vector<std::unique_ptr<LoadedPlugin>> plugins_;
};

}  // namespace kestrel
