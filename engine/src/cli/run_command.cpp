#include <spdlog/spdlog.h>

#include <filesystem>
#include <algorithm>
#include <iostream>

#include "cli/commands.hpp"
#include "estimation/solution_health.hpp"
#include "estimation/session.hpp"
#include "io/output_lock.hpp"
#include "io/output_stage.hpp"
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
  std::string status = "ok";
  std::size_t warnings = 0;
  {
    Session session(p);
    session.Prepare();  // set-up checks before anything is written
    CheckOutputLocation(dir);    // read-only or full: refused now, not at the end
    const OutputLock lock(dir);  // one run per folder (io/output_lock.hpp)
    // Every output goes to a stage inside the folder and moves in when the
    // run has ended (io/output_stage.hpp): a run killed at any moment leaves
    // the folder holding the previous run's files, all of them, and only them.
    OutputStage stage(dir);
    const std::string staged = stage.path();
    WriteResolvedPipeline(p, staged, "pipeline.resolved.yaml");
    if (!o.quiet) spdlog::info("running pipeline '{}' ({}), estimator {}", p.name, o.pipeline, p.estimator.String("type"));
    session.StreamOutputsTo(staged);  // trajectories written as their states become final
    try {
      session.Run();
      files = WriteRunOutputs(session, staged);
    } catch (...) {
      // A failed run leaves the previous run's outputs as they were, and its
      // own resolved pipeline beside them under a name of its own.
      stage.Abandon("pipeline.resolved.yaml", "pipeline.failed.yaml");
      throw;
    }
    files.insert(files.begin(), (std::filesystem::path(staged) / "pipeline.resolved.yaml").string());
    files = stage.Commit(files, {"pipeline.failed.yaml"});
    const RunReport& r = session.report();
    if (!o.quiet) {
      long factors = 0;
      for (const auto& s : r.instances) factors += s.factors;
      if (r.estimator == "fixed_lag") {
        const auto& u = r.update_seconds;
        spdlog::info("{} measurements, {} factors, {} fixed-lag updates (median {:.3f} ms, max {:.3f} ms), {:.2f} s",
                     r.measurements, factors, u.count(), 1e3 * u.Quantile(0.5), 1e3 * u.max(), r.wall_seconds);
      } else {
        spdlog::info("{} measurements, {} factors, {} solve(s), final cost {:.6g}, {:.2f} s", r.measurements,
                     factors, r.solves.size(), r.solves.empty() ? 0.0 : r.solves.back().final_cost,
                     r.wall_seconds);
      }
    }
    const SolutionHealth& h = *r.health;
    for (const auto& f : h.findings()) {
      const std::string times = f.count > 1 ? " (" + std::to_string(f.count) + " times)" : "";
      if (f.level == HealthFinding::kDiverged) spdlog::error("health: {}{}", f.message, times);
      else spdlog::warn("health: {}{}", f.message, times);
    }
    status = h.Status();
    warnings = h.findings().size();
  }
  std::cout << "outputs in " << std::filesystem::absolute(dir).lexically_normal().string() << ":\n";
  for (const auto& f : files) std::cout << "  " << f << "\n";
  if (status == "diverged") {
    std::cerr << "error: the estimate diverged (see the health messages above and summary.json's health section); "
                 "the outputs above hold the diverged solution\n";
    return kExitDiverged;
  }
  if (o.strict && warnings > 0) {
    std::cerr << "error: --strict: " << warnings << " health warning" << (warnings == 1 ? "" : "s") << "\n";
    return kExitStrict;
  }
  return 0;
}

}  // namespace kestrel::cli
