// The plugin contract. A plugin is a shared library (a CMake MODULE built with
// kestrel_add_plugin()) that the engine loads at run time with Boost.DLL. It
// exports three symbols through KESTREL_PLUGIN(describe):
//
//   kestrel_plugin_api_version  int()                       read first, always
//   kestrel_plugin_layout       std::uint64_t()             a fingerprint of the
//                                                           plugin-facing types' sizes
//   kestrel_plugin_descriptor   const PluginDescriptor&()   read only when both match
//
// Example, a whole plugin's registration:
//
//   kestrel::PluginDescriptor Describe() {
//     kestrel::PluginDescriptor d;
//     d.name = "position_prior";
//     d.role = kestrel::PluginRole::kFactor;
//     d.summary = "world-frame position with per-axis sigmas";
//     d.accepted_types = {"position"};
//     d.schema.Vector("sigma", 3, "m", "per-axis standard deviation").Broadcast();
//     d.make_factor = [](const kestrel::FactorSetup& s) { return std::make_unique<MyPlugin>(s); };
//     return d;
//   }
//   KESTREL_PLUGIN(Describe)
//
// Rules (docs/plugin-guide.md): build with the same compiler and standard
// library as the engine; the engine keeps every loaded library for the life of
// the process and destroys every object a plugin made before that.
#pragma once

#include <boost/config.hpp>
#include <boost/dll/alias.hpp>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "kestrel/data_source.hpp"
#include "kestrel/factor_plugin.hpp"
#include "kestrel/motion_model.hpp"
#include "kestrel/params.hpp"
#include "kestrel/stream_processor.hpp"

/// The plugin API version. (Overridable only so that tests can build a plugin
/// of another version; never define it yourself.) Bumped on any change to a plugin-facing header that
/// breaks binary compatibility (layout of a struct a plugin sees, a virtual
/// function added, removed or changed, a changed meaning); see docs/plugin-guide.md.
#ifndef KESTREL_PLUGIN_API_VERSION
#define KESTREL_PLUGIN_API_VERSION 9
#endif

namespace kestrel {

constexpr int kPluginApiVersion = KESTREL_PLUGIN_API_VERSION;

enum class PluginRole { kFactor, kMotionModel, kDataSource, kStreamProcessor };

/// "factor", "motion_model", "data_source", "stream_processor"
const char* PluginRoleName(PluginRole role);


using FactorFactory = std::function<std::unique_ptr<FactorPlugin>(const FactorSetup&)>;
using MotionFactory = std::function<std::unique_ptr<MotionModel>(const MotionSetup&)>;
using SourceFactory = std::function<std::unique_ptr<DataSource>(const SourceSetup&)>;
using StreamFactory = std::function<std::unique_ptr<StreamProcessor>(const StreamSetup&)>;

struct PluginDescriptor {
  int api_version = kPluginApiVersion;
  std::string name;     ///< unique among all plugins found; used as `plugin:` in pipelines
  std::string version;  ///< the plugin's own version, e.g. "1.0.0"
  PluginRole role = PluginRole::kFactor;
  std::string summary;  ///< one line
  /// Longer Markdown: the model (residual), frames, units, usage. Printed by
  /// `kestrel plugins --describe` and in docs/plugins/<name>.md.
  std::string description;
  ParamSchema schema;   ///< every parameter the plugin takes
  std::vector<std::string> accepted_types;  ///< measurement types it consumes (factor, motion, stream; empty stream: any)
  /// Stream processors: the type of the measurements they emit ("" = the input's type).
  std::string output_type;
  /// The plugin applies FactorSetup/MotionSetup::sensor_frame. Instances of a
  /// plugin without it may not name a `sensor_frame:` (a transform the plugin
  /// would ignore is an error, not a silently wrong answer).
  bool takes_sensor_frame = false;
  /// Set the one factory that matches the role.
  FactorFactory make_factor;
  MotionFactory make_motion;
  SourceFactory make_source;
  StreamFactory make_stream;
};


/// A fingerprint of the sizes of the types that cross the plugin boundary.
/// Compiled into both the engine and each plugin: a plugin built against
/// other headers (a forgotten API version bump, a partial rebuild) is refused
/// instead of crashing. Inline on purpose: it must be evaluated in each binary.
inline std::uint64_t PluginLayoutFingerprint() {
  const std::uint64_t sizes[] = {sizeof(Measurement), sizeof(MeasurementType), sizeof(ParamValue),
                                 sizeof(ParamSpec),   sizeof(Params),          sizeof(NavState),
                                 sizeof(StateInfo),   sizeof(FactorSetup),     sizeof(MotionSetup),
                                 sizeof(SourceSetup), sizeof(TopicInfo),       sizeof(PluginDescriptor),
                                 sizeof(Error),       sizeof(ConfigError),     sizeof(Diagnostic),
                                 sizeof(SensorFrame), sizeof(StreamSetup), sizeof(VariableInfo)};
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a over the sizes
  for (std::uint64_t v : sizes) h = (h ^ v) * 1099511628211ULL;
  return h;
}

}  // namespace kestrel

/// Registers a plugin: `describe` is a function returning a PluginDescriptor.
/// Use once per plugin library, at namespace scope.
#define KESTREL_PLUGIN(describe)                                                  \
  namespace kestrel_plugin_export {                                                \
  inline int ApiVersion() { return KESTREL_PLUGIN_API_VERSION; }                   \
  inline std::uint64_t Layout() { return ::kestrel::PluginLayoutFingerprint(); }   \
  inline const ::kestrel::PluginDescriptor& Descriptor() {                         \
    static const ::kestrel::PluginDescriptor descriptor = describe();              \
    return descriptor;                                                             \
  }                                                                                \
  }                                                                                \
  BOOST_DLL_ALIAS(kestrel_plugin_export::ApiVersion, kestrel_plugin_api_version)   \
  BOOST_DLL_ALIAS(kestrel_plugin_export::Layout, kestrel_plugin_layout)            \
  BOOST_DLL_ALIAS(kestrel_plugin_export::Descriptor, kestrel_plugin_descriptor)
