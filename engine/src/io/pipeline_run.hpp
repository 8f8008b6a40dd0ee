// What `kestrel validate` checks and `kestrel run` does, in one place for the
// command and the Python module (python/): load a pipeline (extends, --set,
// the plugin scan, every value validated), check it against its data
// (Session::Prepare), and run it into its output folder (one run per folder,
// outputs staged and moved in when the run has ended, io/output_stage.hpp).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "estimation/session.hpp"
#include "pipeline/pipeline.hpp"
#include "plugins/plugin_registry.hpp"

namespace kestrel {

/// A validated pipeline and the registry its plugins come from. The registry
/// is held by pointer, so that moving this keeps the pipeline's plugin
/// pointers valid; it outlives every session made from the pipeline.
struct LoadedPipeline {
  std::unique_ptr<PluginRegistry> registry;
  Pipeline pipeline;
};

/// LoadPipelineTree, the plugin scan (the tree's plugin_paths, then
/// PluginRegistry::SearchPath), ParsePipeline. Throws ConfigError, PluginError.
LoadedPipeline LoadPipeline(const std::string& file, const std::vector<std::string>& overrides);

/// Session::Prepare without running: the data source's topics against the
/// factors, the plugins' set-up checks (what `kestrel validate` adds to parsing).
void CheckPipelineData(const Pipeline& pipeline);

/// The run's messages, as `kestrel run` prints them (spdlog) and the Python
/// module logs them (logging.getLogger("kestrel")).
struct RunLog {
  enum Level { kInfo, kWarning, kError };
  std::function<void(Level, const std::string&)> write;  ///< empty: silent
  bool progress = true;  ///< the start and summary lines (kInfo); health findings always go out
  void operator()(Level level, const std::string& message) const {
    if (write && (level != kInfo || progress)) write(level, message);
  }
};

struct PipelineRunOptions {
  std::string output_dir;    ///< "" : the pipeline's outputs.dir
  RunLog log;
  bool keep_states = false;  ///< the trajectories also in memory, for `inspect` (TrajectoryRecorder::states)
  /// Called with the finished session after its outputs are in place (before
  /// the session is destroyed), e.g. to copy its trajectories.
  std::function<void(const Session&)> inspect;
};

struct PipelineRunResult {
  std::string output_dir;          ///< absolute, normalised
  std::vector<std::string> files;  ///< every file written, as committed
  std::string summary_json;        ///< summary.json's text (also when outputs.summary is false)
  std::string status = "ok";       ///< health: ok, warnings or diverged (SolutionHealth::Status)
  std::size_t warnings = 0;        ///< health findings
};

/// Runs the pipeline into its output folder. Throws kestrel::Error (the
/// previous run's outputs stay as they were; pipeline.failed.yaml beside them).
/// A diverged estimate is a result (status "diverged"), not an exception.
PipelineRunResult RunPipeline(const Pipeline& pipeline, const PipelineRunOptions& options);

}  // namespace kestrel
