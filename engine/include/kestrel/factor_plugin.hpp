// Role "factor": turns the measurements of a topic into factors.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kestrel/error.hpp"
#include "kestrel/factor_context.hpp"
#include "kestrel/measurement.hpp"
#include "kestrel/params.hpp"
#include "kestrel/sensor_frame.hpp"
#include "kestrel/variable.hpp"

namespace kestrel {

/// What a factor plugin instance is created with.
struct FactorSetup {
  std::string instance;             ///< the instance's name in the pipeline, e.g. "lidar"
  std::string topic;                ///< the topic it consumes ("" when it has none)
  std::string topic_type;           ///< the topic's measurement type
  std::vector<std::string> bodies;  ///< bodies it acts on, as configured (`body` or `between`)
  std::vector<int> body_ids;        ///< the same, as engine body ids
  Params params;                    ///< validated against the plugin's schema
  /// The instance's `sensor_frame:` resolved to one of its bodies' frames;
  /// empty when it names none (the measurements are in the body frame). Only
  /// plugins with PluginDescriptor::takes_sensor_frame get one.
  std::optional<SensorFrame> sensor_frame;
  /// Every variable declared under `variables:`; find one a parameter names
  /// with Variable().
  std::vector<VariableInfo> variables;

  /// The variable that the string parameter `key` names, of `kind` and
  /// dimension `dim` (0: any); a ConfigError at the key otherwise.
  const VariableInfo& Variable(const std::string& key, VariableKind kind, int dim = 0) const {
    return FindVariable(params, key, variables, kind, dim);
  }

  /// Set by the engine; call through DeclareVariable.
  std::function<VariableInfo(const VariableRequest&)> declare_variable;

  /// Declares a variable of the instance's own (see VariableRequest): in the
  /// graph from now on, estimated with the trajectory and reported as
  /// "<instance>.<name>". Call it from the plugin's constructor. A request that
  /// is not valid (a bad name, dimension, initial value or sigma, a name the
  /// instance declared already) is a PluginError.
  VariableInfo DeclareVariable(const VariableRequest& request) const {
    if (!declare_variable) throw PluginError("instance '" + instance + "': DeclareVariable outside the engine");
    return declare_variable(request);
  }
};

class FactorPlugin {
 public:
  virtual ~FactorPlugin() = default;

  /// Called for every measurement of the instance's topic, in time order.
  /// Every state of every body up to the measurement's stamp exists, as far
  /// as that body's motion data has arrived (states never outrun it).
  virtual void OnMeasurement(const Measurement& measurement, FactorContext& ctx) = 0;

  /// Called after a state of any body is created (optional).
  virtual void OnNewState(const StateInfo& /*state*/, FactorContext& /*ctx*/) {}

  /// Called once after the last measurement (optional).
  virtual void Finish(FactorContext& /*ctx*/) {}
};

}  // namespace kestrel
