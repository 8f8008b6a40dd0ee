#include "io/pipeline_run.hpp"

#include <cstdarg>
#include <cstdio>
#include <filesystem>

#include "estimation/solution_health.hpp"
#include "io/output_lock.hpp"
#include "io/output_stage.hpp"
#include "io/run_outputs.hpp"

namespace kestrel {

LoadedPipeline LoadPipeline(const std::string& file, const std::vector<std::string>& overrides) {
  LoadedPipeline lp;
  lp.registry = std::make_unique<PluginRegistry>();
  config::Node tree = LoadPipelineTree(file, overrides);
  lp.registry->Scan(PluginRegistry::SearchPath(PipelinePluginPaths(tree)));
  lp.pipeline = ParsePipeline(tree, file, *lp.registry);
  return lp;
}

void CheckPipelineData(const Pipeline& pipeline) { Session(pipeline).Prepare(); }

namespace {
std::string Format(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Format(const char* format, ...) {
  char buf[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  return buf;
}

void LogSummaryLine(const RunReport& r, const RunLog& log) {
  long factors = 0;
  for (const auto& s : r.instances) factors += s.factors;
  if (r.estimator == "fixed_lag") {
    const auto& u = r.update_seconds;
    log(RunLog::kInfo, Format("%ld measurements, %ld factors, %ld fixed-lag updates (median %.3f ms, max %.3f ms), %.2f s",
                              static_cast<long>(r.measurements), factors, static_cast<long>(u.count()),
                              1e3 * u.Quantile(0.5), 1e3 * u.max(), r.wall_seconds));
  } else {
    log(RunLog::kInfo, Format("%ld measurements, %ld factors, %zu solve(s), final cost %.6g, %.2f s",
                              static_cast<long>(r.measurements), factors, r.solves.size(),
                              r.solves.empty() ? 0.0 : r.solves.back().final_cost, r.wall_seconds));
  }
}
}  // namespace

PipelineRunResult RunPipeline(const Pipeline& p, const PipelineRunOptions& o) {
  PipelineRunResult result;
  const std::string dir = o.output_dir.empty() ? p.output_dir : o.output_dir;
  Session session(p);
  session.Prepare();           // set-up checks before anything is written
  CheckOutputLocation(dir);    // read-only or full: refused now, not at the end
  const OutputLock lock(dir);  // one run per folder (io/output_lock.hpp)
  // Every output goes to a stage inside the folder and moves in when the
  // run has ended (io/output_stage.hpp): a run killed at any moment leaves
  // the folder holding the previous run's files, all of them, and only them.
  OutputStage stage(dir);
  const std::string staged = stage.path();
  WriteResolvedPipeline(p, staged, "pipeline.resolved.yaml");
  o.log(RunLog::kInfo, "running pipeline '" + p.name + "' (" + p.file + "), estimator " + p.estimator.String("type"));
  session.StreamOutputsTo(staged);  // trajectories written as their states become final
  session.archive().KeepStates(o.keep_states);
  std::vector<std::string> files;
  try {
    session.Run();
    files = WriteRunOutputs(session, staged, &result.summary_json);
  } catch (...) {
    // A failed run leaves the previous run's outputs as they were, and its
    // own resolved pipeline beside them under a name of its own.
    stage.Abandon("pipeline.resolved.yaml", "pipeline.failed.yaml");
    throw;
  }
  files.insert(files.begin(), (std::filesystem::path(staged) / "pipeline.resolved.yaml").string());
  result.files = stage.Commit(files, {"pipeline.failed.yaml"});
  const RunReport& r = session.report();
  LogSummaryLine(r, o.log);
  const SolutionHealth& h = *r.health;
  for (const auto& f : h.findings()) {
    const std::string times = f.count > 1 ? " (" + std::to_string(f.count) + " times)" : "";
    o.log(f.level == HealthFinding::kDiverged ? RunLog::kError : RunLog::kWarning, "health: " + f.message + times);
  }
  result.status = h.Status();
  result.warnings = h.findings().size();
  result.output_dir = std::filesystem::absolute(dir).lexically_normal().string();
  if (o.inspect) o.inspect(session);
  return result;
}

}  // namespace kestrel
