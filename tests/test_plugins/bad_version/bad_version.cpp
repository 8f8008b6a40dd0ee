// A plugin built against another plugin API version (99): the engine must
// refuse it with both versions and the file in the message.
#define KESTREL_PLUGIN_API_VERSION 99
#include "kestrel/plugin.hpp"

namespace {
kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "test_bad_version";
  d.version = "0.0.1";
  d.role = kestrel::PluginRole::kFactor;
  return d;
}
}  // namespace

KESTREL_PLUGIN(Describe)
