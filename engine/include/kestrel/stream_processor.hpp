// Role "stream processor": a derived stream, measurements in, measurements out
// (docs/pipeline.md, "streams"). Declared under `streams:`, it reads one topic
// (a source's or another stream's) and its output is a topic like any other.
#pragma once

#include <memory>
#include <string>

#include "kestrel/measurement.hpp"
#include "kestrel/params.hpp"

namespace kestrel {

struct StreamSetup {
  std::string stream;      ///< the derived stream's name (its key under streams:), the output topic
  std::string input;       ///< the input topic
  std::string input_type;  ///< its measurement type
  Params params;           ///< validated against the plugin's schema
};

/// Where a processor puts its output; valid only during the call it is passed to.
class StreamOutput {
 public:
  virtual ~StreamOutput() = default;
  /// Emits a measurement of the stream. The engine sets its topic to the
  /// stream's name and its type to the stream's output type, and delivers it
  /// at once. Its stamp must not be after the input measurement's being
  /// processed; nor before the stream's previous one (a PluginError).
  virtual void Emit(Measurement measurement) = 0;
  /// Counts an input measurement the stream leaves out, with the reason
  /// (summary.json, under the stream). Nothing is dropped silently.
  virtual void Drop(const Measurement& input, const std::string& reason) = 0;
};

class StreamProcessor {
 public:
  virtual ~StreamProcessor() = default;
  /// Every measurement of the input topic, in nondecreasing stamp order.
  virtual void OnMeasurement(const Measurement& measurement, StreamOutput& out) = 0;
  /// Once after the input's last measurement (optional).
  virtual void Finish(StreamOutput& /*out*/) {}
};

}  // namespace kestrel
