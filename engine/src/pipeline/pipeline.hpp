// The pipeline DSL, version 1 (docs/pipeline.md): loading (extends, --set),
// validation of every value (engine sections against their schemas, plugin
// sections against the plugin's declared schema), all errors at once.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "config/config_node.hpp"
#include "kestrel/params.hpp"
#include "kestrel/sensor_frame.hpp"
#include "pipeline/frames.hpp"
#include "pipeline/variables.hpp"
#include "plugins/plugin_registry.hpp"

namespace kestrel {

constexpr int kPipelineDslVersion = 1;

/// A section that names a plugin and carries its parameters.
struct PluginSection {
  const LoadedPlugin* plugin = nullptr;
  Params params;
  SourceLocation where;
};

/// `sensor_frame:` of a motion section or factor instance.
struct SensorFrameConfig {
  std::string name;                        ///< as written ("" = none)
  SourceLocation where;
  std::optional<SensorFrame> resolved;     ///< set by ParsePipeline when `name` is given
};

struct MotionConfig : PluginSection {
  std::string topic;
  SourceLocation topic_where;
  SensorFrameConfig sensor_frame;
};

struct BodyConfig {
  std::string name;
  SourceLocation where;
  std::string frame;                    ///< bodies.X.frame (default: the body's name)
  bool position_only = false;           ///< kind: position
  std::optional<MotionConfig> motion;
  double rate_hz = 0;                   ///< states.rate_hz
  std::string follow;                   ///< states.follow: one state per state of that body
  std::string truth_topic;              ///< "" when none
  std::string truth_alignment = "none"; ///< none, se3, sim3, posyaw (metrics)
  SourceLocation truth_where;
  Params initial;                       ///< InitialSchema()
  Params prior;                         ///< PriorSchema()
};

struct FactorConfig : PluginSection {
  std::string name;
  std::string topic;
  SourceLocation topic_where;
  std::vector<std::string> bodies;
  SourceLocation bodies_where;
  bool enabled = true;
  std::string loss = "none";  ///< robust.loss
  double loss_scale = 1.0;    ///< robust.scale
  double gate_probability = 0;  ///< gate.chi2; 0 = no gate
  bool nearest = false;       ///< association: nearest
  SensorFrameConfig sensor_frame;
};

/// A derived stream (streams:): a stream processor reading one topic.
struct StreamConfig : PluginSection {
  std::string name;   ///< the output topic
  std::string input;  ///< a source topic or an earlier stream
  SourceLocation input_where;
  /// A flag topic the stream's flags are compared with (summary.json: precision,
  /// recall); "" none.
  std::string reference;
  SourceLocation reference_where;
};

struct Pipeline {
  std::string file;   ///< the pipeline file as given
  config::Node tree;  ///< resolved tree (after extends and --set)
  int version = kPipelineDslVersion;
  std::string name;
  std::vector<std::string> plugin_paths;  ///< absolute
  PluginSection data;
  std::vector<StreamConfig> streams;  ///< in file order
  std::vector<VariableDecl> variables;  ///< `variables:`, in file order
  std::string frame = "enu";
  std::vector<BodyConfig> bodies;
  FrameTree frames;  ///< the `frames:` section
  Params estimator;  ///< EstimatorSchema()
  std::vector<FactorConfig> factors;  ///< enabled and disabled, in file order
  Params outputs;    ///< OutputsSchema()
  std::string output_dir;  ///< outputs.dir with ${name} substituted (relative to the cwd)

  int BodyIndex(const std::string& name) const;
};

/// Reads the file with its extends chain and applies the overrides.
config::Node LoadPipelineTree(const std::string& file, const std::vector<std::string>& overrides);

/// plugin_paths of a tree (absolute), for the registry scan before parsing.
std::vector<std::string> PipelinePluginPaths(const config::Node& tree);

/// Validates the whole tree; throws ConfigError with every problem.
Pipeline ParsePipeline(const config::Node& tree, const std::string& file,
                       const PluginRegistry& registry);

/// Schemas of the engine's own sections (also used by docs and `kestrel schema`).
ParamSchema SolverSchema();
ParamSchema EstimatorSchema();
ParamSchema InitializationSchema();
ParamSchema InitialSchema();
ParamSchema PriorSchema();
ParamSchema OutputsSchema();
ParamSchema RobustSchema();
ParamSchema GateSchema();
ParamSchema StatesSchema();

/// Keys of a factor instance that belong to the engine, not the plugin.
const std::vector<std::string>& FactorReservedKeys();

}  // namespace kestrel
