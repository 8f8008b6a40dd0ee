// Opens a data-source plugin the way the engine does: the YAML text is written
// to `yaml_file`, validated against the plugin's schema (as a `data:` section)
// and handed to its factory. Throws what the engine would report.
#pragma once

#include <memory>
#include <string>

#include "kestrel/data_source.hpp"
#include "plugins/plugin_registry.hpp"

namespace kestrel::test {

std::unique_ptr<DataSource> OpenSource(const PluginRegistry& registry, const std::string& plugin,
                                       const std::string& yaml_file, const std::string& yaml);

}  // namespace kestrel::test
