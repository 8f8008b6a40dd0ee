#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>

#include "cli/commands.hpp"
#include "estimation/session.hpp"
#include "io/run_outputs.hpp"
#include "pipeline/pipeline.hpp"

namespace kestrel::cli {

namespace {
Pipeline LoadAndValidate(const RunOptions& o, PluginRegistry& registry) {
  config::Node tree = LoadPipelineTree(o.pipeline, o.overrides);
  registry.Scan(PluginRegistry::SearchPath(PipelinePluginPaths(tree)));
  return ParsePipeline(tree, o.pipeline, registry);
}
}  // namespace

int Validate(const RunOptions& o) {
  PluginRegistry registry;
  Pipeline p = LoadAndValidate(o, registry);
  Session(p).Prepare();  // the data source's topics against the factors, plugin set-up checks
  std::cout << o.pipeline << ": valid (" << p.bodies.size() << " bodies, " << p.factors.size()
            << " factor instances)\n";
  return 0;
}

int Run(const RunOptions& o) {
  PluginRegistry registry;  // outlives the session: plugin code stays loaded
  Pipeline p = LoadAndValidate(o, registry);
  std::string dir = o.output_dir.empty() ? p.output_dir : o.output_dir;
  std::vector<std::string> files;
  {
    Session session(p);
    session.Prepare();             // set-up checks before anything is written
    WriteResolvedPipeline(p, dir);  // before the run, so a failed run keeps it
    if (!o.quiet) spdlog::info("running pipeline '{}' ({})", p.name, o.pipeline);
    session.Run();
    files = WriteRunOutputs(session, dir);
    if (!o.quiet) {
      const RunReport& r = session.report();
      long factors = 0;
      for (const auto& s : r.instances) factors += s.factors;
      spdlog::info("{} measurements, {} factors, {} solve(s), final cost {:.6g}, {:.2f} s", r.measurements,
                   factors, r.solves.size(), r.solves.empty() ? 0.0 : r.solves.back().final_cost,
                   r.wall_seconds);
    }
  }
  std::cout << "outputs in " << std::filesystem::absolute(dir).lexically_normal().string() << ":\n";
  std::cout << "  " << (std::filesystem::path(dir) / "pipeline.resolved.yaml").string() << "\n";
  for (const auto& f : files) std::cout << "  " << f << "\n";
  return 0;
}

}  // namespace kestrel::cli
