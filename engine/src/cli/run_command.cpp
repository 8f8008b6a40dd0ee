#include <spdlog/spdlog.h>

#include <iostream>

#include "cli/commands.hpp"
#include "io/pipeline_run.hpp"

namespace kestrel::cli {

int Validate(const RunOptions& o) {
  const LoadedPipeline lp = LoadPipeline(o.pipeline, o.overrides);
  CheckPipelineData(lp.pipeline);  // the data source's topics against the factors, plugin set-up checks
  std::cout << o.pipeline << ": valid (" << lp.pipeline.bodies.size() << " bodies, " << lp.pipeline.factors.size()
            << " factor instances)\n";
  return 0;
}

int Run(const RunOptions& o) {
  const LoadedPipeline lp = LoadPipeline(o.pipeline, o.overrides);  // the registry outlives the session
  PipelineRunOptions ro;
  ro.output_dir = o.output_dir;
  ro.log.progress = !o.quiet;
  ro.log.write = [](RunLog::Level level, const std::string& message) {
    if (level == RunLog::kError) spdlog::error("{}", message);
    else if (level == RunLog::kWarning) spdlog::warn("{}", message);
    else spdlog::info("{}", message);
  };
  const PipelineRunResult r = RunPipeline(lp.pipeline, ro);
  std::cout << "outputs in " << r.output_dir << ":\n";
  for (const auto& f : r.files) std::cout << "  " << f << "\n";
  if (r.status == "diverged") {
    std::cerr << "error: the estimate diverged (see the health messages above and summary.json's health section); "
                 "the outputs above hold the diverged solution\n";
    return kExitDiverged;
  }
  if (o.strict && r.warnings > 0) {
    std::cerr << "error: --strict: " << r.warnings << " health warning" << (r.warnings == 1 ? "" : "s") << "\n";
    return kExitStrict;
  }
  return 0;
}

}  // namespace kestrel::cli
