#include "plugins/plugin_registry.hpp"

#include <dlfcn.h>

#include <mutex>
#include <boost/dll/runtime_symbol_info.hpp>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>

namespace kestrel {
namespace fs = std::filesystem;

const char* PluginRoleName(PluginRole role) {
  switch (role) {
    case PluginRole::kFactor: return "factor";
    case PluginRole::kMotionModel: return "motion_model";
    case PluginRole::kDataSource: return "data_source";
    case PluginRole::kStreamProcessor: return "stream_processor";
  }
  return "?";
}

std::string PluginRegistry::BundledPluginDir() {
  // Beside the engine library (<prefix>/<libdir>/libkestrel.so), whichever
  // program loaded it: the kestrel command, a test, the Python module.
  const fs::path lib = boost::dll::this_line_location().string();
  return (lib.parent_path() / "kestrel" / "plugins").lexically_normal().string();
}

std::vector<std::string> PluginRegistry::SearchPath(const std::vector<std::string>& pipeline_paths) {
  std::vector<std::string> dirs = pipeline_paths;
  if (const char* env = std::getenv("KESTREL_PLUGIN_PATH")) {
    std::string s = env;
    std::size_t start = 0;
    while (start <= s.size()) {
      std::size_t colon = s.find(':', start);
      std::string part = s.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
      if (!part.empty()) dirs.push_back(fs::absolute(part).lexically_normal().string());
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
  }
  dirs.push_back(BundledPluginDir());
  return dirs;
}

const LoadedPlugin& PluginRegistry::Load(const std::string& file) {
  auto lib = std::make_unique<boost::dll::shared_library>();
  boost::dll::fs::error_code ec;
  lib->load(file, boost::dll::load_mode::default_mode, ec);
  if (ec) {
    // The loader's own reason (a missing dependency, a wrong architecture, not
    // an ELF file): Boost 1.74 reports every dlopen failure as "Bad file
    // descriptor", while dlerror() still holds what the loader said.
    const char* why = dlerror();
    throw PluginError(file + ": cannot be loaded as a shared library: " + (why ? std::string(why) : ec.message()));
  }
  if (!lib->has("kestrel_plugin_api_version") || !lib->has("kestrel_plugin_descriptor"))
    throw PluginError(file +
                      ": not a Kestrel plugin (it exports no kestrel_plugin_api_version / "
                      "kestrel_plugin_descriptor; build plugins with kestrel_add_plugin() and "
                      "KESTREL_PLUGIN(describe))");
  auto version = lib->get_alias<int()>("kestrel_plugin_api_version");
  int got = version();
  if (got != kPluginApiVersion)
    throw PluginError(file + ": wrong plugin API version: the plugin was built for API " +
                      std::to_string(got) + ", this engine supports API " +
                      std::to_string(kPluginApiVersion) + "; rebuild the plugin against this Kestrel");
  if (!lib->has("kestrel_plugin_layout"))
    throw PluginError(file + ": not a Kestrel plugin of API " + std::to_string(kPluginApiVersion) +
                      " (no kestrel_plugin_layout symbol); rebuild the plugin against this Kestrel");
  const std::uint64_t layout = lib->get_alias<std::uint64_t()>("kestrel_plugin_layout")();
  if (layout != PluginLayoutFingerprint())
    throw PluginError(file + ": built against different Kestrel headers (type layout fingerprint " +
                      std::to_string(layout) + ", this engine " + std::to_string(PluginLayoutFingerprint()) +
                      ") although both say API " + std::to_string(got) + "; rebuild the plugin against this Kestrel");
  auto describe = lib->get_alias<const PluginDescriptor&()>("kestrel_plugin_descriptor");
  const PluginDescriptor& d = describe();
  std::string problem;
  if (d.api_version != kPluginApiVersion) problem = "descriptor API version mismatch";
  else if (d.name.empty()) problem = "the descriptor has no name";
  else if (d.role == PluginRole::kFactor && !d.make_factor) problem = "factor plugin without make_factor";
  else if (d.role == PluginRole::kMotionModel && !d.make_motion) problem = "motion model without make_motion";
  else if (d.role == PluginRole::kDataSource && !d.make_source) problem = "data source without make_source";
  else if (d.role == PluginRole::kStreamProcessor && !d.make_stream) problem = "stream processor without make_stream";
  if (!problem.empty()) throw PluginError(file + ": invalid Kestrel plugin: " + problem);
  auto loaded = std::make_unique<LoadedPlugin>();
  loaded->file = file;
  loaded->descriptor = &d;
  // Keep the library loaded for the life of the process: objects, exceptions
  // and std::function targets made by plugin code may outlive this registry
  // (an exception thrown by a plugin unwinds past it, for one). The list is
  // deliberately never destroyed.
  // Registries in several threads (the Python module's runs) share the list: locked.
  static auto* resident = new std::vector<std::unique_ptr<boost::dll::shared_library>>();
  static std::mutex resident_mutex;
  {
    std::lock_guard<std::mutex> lock(resident_mutex);
    resident->push_back(std::move(lib));
  }
  plugins_.push_back(std::move(loaded));
  return *plugins_.back();
}

void PluginRegistry::Scan(const std::vector<std::string>& dirs) {
  std::vector<std::string> problems;
  std::set<std::string> seen_files;
  for (const auto& p : plugins_) seen_files.insert(p->file);
  for (const auto& dir : dirs) {
    searched_.push_back(dir);
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<std::string> files;
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (entry.is_regular_file() && entry.path().extension() == ".so")
        files.push_back(fs::canonical(entry.path()).string());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      if (!seen_files.insert(f).second) continue;  // same file reached twice
      try {
        Load(f);
      } catch (const PluginError& e) {
        problems.push_back(e.what());
      }
    }
  }
  // Two plugins of one name.
  for (std::size_t i = 0; i < plugins_.size(); ++i)
    for (std::size_t j = i + 1; j < plugins_.size(); ++j)
      if (plugins_[i]->d().name == plugins_[j]->d().name)
        problems.push_back("two plugins are named '" + plugins_[i]->d().name + "': " +
                           plugins_[i]->file + " and " + plugins_[j]->file +
                           "; remove one or take its folder off the plugin search path");
  if (!problems.empty()) {
    std::string msg = "plugin error" + std::string(problems.size() > 1 ? "s" : "") + ":";
    for (const auto& p : problems) msg += "\n  " + p;
    throw PluginError(msg);
  }
}

const LoadedPlugin* PluginRegistry::Find(const std::string& name) const {
  for (const auto& p : plugins_)
    if (p->d().name == name) return p.get();
  return nullptr;
}

const LoadedPlugin& PluginRegistry::Get(const std::string& name) const {
  if (const LoadedPlugin* p = Find(name)) return *p;
  std::string msg = "plugin '" + name + "' not found; searched:";
  for (const auto& s : searched_) msg += " " + s;
  msg += "; available:";
  for (const auto& p : plugins_) msg += " " + p->d().name;
  throw PluginError(msg);
}

std::vector<const LoadedPlugin*> PluginRegistry::All() const {
  std::vector<const LoadedPlugin*> all;
  for (const auto& p : plugins_) all.push_back(p.get());
  std::sort(all.begin(), all.end(),
            [](const LoadedPlugin* a, const LoadedPlugin* b) { return a->d().name < b->d().name; });
  return all;
}

}  // namespace kestrel
