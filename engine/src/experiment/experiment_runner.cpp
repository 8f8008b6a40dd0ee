#include "experiment/experiment_runner.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "experiment/experiment_config.hpp"
#include "experiment/experiment_tables.hpp"
#include "experiment/process_pool.hpp"
#include "experiment/scenario_file.hpp"
#include "experiment/slurm_backend.hpp"
#include "io/atomic_file.hpp"
#include "plugins/plugin_registry.hpp"
#include "util/find_program.hpp"

#ifndef KESTREL_VERSION
#define KESTREL_VERSION "unknown"
#endif
#ifndef KESTREL_GIT_REVISION
#define KESTREL_GIT_REVISION "unknown"
#endif
#ifndef KESTREL_SOURCE_DIR
#define KESTREL_SOURCE_DIR ""
#endif

namespace kestrel {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string FiguresScript() {
  const fs::path bin = EngineProgramDir();
  for (const fs::path& p : {bin.parent_path() / "share" / "kestrel" / "kestrel_figures.py",
                            fs::path(KESTREL_SOURCE_DIR) / "scripts" / "kestrel_figures.py"})
    if (!p.empty() && fs::exists(p)) return p.string();
  return "";
}

json Provenance(const ExperimentConfig& e, const std::vector<std::string>& argv) {
  json p;
  p["engine_version"] = KESTREL_VERSION;
  p["git_revision"] = KESTREL_GIT_REVISION;
  p["kestrel"] = KestrelCommand();
  p["experiment"] = fs::absolute(e.file).string();
  if (!e.scenario_file.empty()) p["scenario"] = {{"file", e.scenario_file}, {"set", e.scenario_sets}};
  else if (!e.simulator.empty()) p["scenario"] = {{"program", e.simulator}, {"args", e.simulator_args}};
  p["command"] = argv;
  try {
    PluginRegistry registry;
    registry.Scan(PluginRegistry::SearchPath({}));
    for (const LoadedPlugin* lp : registry.All())
      p["plugins"].push_back({{"name", lp->d().name}, {"version", lp->d().version}, {"file", lp->file}});
  } catch (const Error& err) {
    p["plugins_error"] = err.what();
  }
  return p;
}

// OUT/sweeps.json: each sweep's axes and grid points, for the figures.
json SweepsJson(const ExperimentConfig& e) {
  json sweeps = json::array();
  for (const Sweep& s : e.sweeps) {
    json j{{"name", s.name}, {"description", s.description}, {"axes", json::array()}, {"points", json::array()}};
    for (const auto& a : s.axes) {
      json values = json::array();
      for (const auto& v : a.values) values.push_back(SweepValueText(v));
      j["axes"].push_back({{"key", a.key}, {"label", a.label}, {"log", a.log}, {"numeric", a.numeric}, {"values", values}});
    }
    for (const auto& v : e.variants)
      if (v.sweep == s.name) j["points"].push_back({{"variant", v.name}, {"values", v.sweep_values}});
    sweeps.push_back(j);
  }
  return {{"sweeps", sweeps}};
}

}  // namespace

ExperimentResult RunExperiment(const ExperimentOptions& o) {
  ExperimentResult result;
  ExperimentConfig e = LoadExperiment(o.file);
  if (o.seeds > 0) {
    if (!e.dataset_dir.empty())
      throw Error(o.file + ": --seeds needs a simulated scenario; this experiment reads one data set (dataset:)");
    e.seeds.clear();
    for (long s = 1; s <= o.seeds; ++s) e.seeds.push_back(s);
  }
  const std::string out = fs::absolute(o.output_dir.empty() ? "results/" + e.name : o.output_dir).lexically_normal().string();
  const int parallel = o.parallel > 0 ? o.parallel : std::max(1u, std::thread::hardware_concurrency());
  if (!o.backend.empty()) {
    if (o.backend != "local" && o.backend != "slurm") throw Error("--backend: expected local or slurm, found " + o.backend);
    e.backend = o.backend;
  }
  if (!o.partition.empty()) {
    if (o.partition.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.,-") !=
        std::string::npos)
      throw Error("--partition: expected a partition name (letters, digits, _ . , -), found '" + o.partition + "'");
    e.slurm.partition = o.partition;
  }
  if (o.max_parallel > 0) e.slurm.max_parallel = o.max_parallel;
  if (o.runs_per_task > 0) e.slurm.runs_per_task = o.runs_per_task;
  const bool slurm = e.backend == "slurm";
  EnsureDirectory(out);
  if (slurm) {
    for (const auto& note : CheckSlurmSetup(out))
      if (!o.quiet) std::cerr << "note: " << note << "\n";
    WaitForEarlierSubmissions(out, o.quiet);
  } else if (fs::exists(out + "/slurm/jobs.txt")) {
    bool have_squeue = true;  // a local rerun must not run what a Slurm submission still runs
    try {
      FindProgram("squeue");
    } catch (const Error&) {
      have_squeue = false;
    }
    if (have_squeue) WaitForEarlierSubmissions(out, o.quiet);
    else if (!o.quiet)
      std::cerr << "note: " << out << "/slurm/jobs.txt lists Slurm submissions, and squeue is not here to tell "
                << "whether their tasks still run\n";
  }
  {
    std::ifstream in(o.file);
    std::stringstream ss;
    ss << in.rdbuf();
    WriteFileAtomically(out + "/experiment.yaml", ss.str());
  }
  if (!e.scenario_file.empty())  // the scenario as simulated: after extends and scenario.set (the seed varies)
    WriteFileAtomically(out + "/scenario.resolved.yaml",
                        "# " + e.scenario_file + " with extends and scenario.set applied; kestrel simulate adds --seed N\n" +
                            config::ToYaml(LoadScenarioFile(e.scenario_file, e.scenario_sets).tree));
  std::string order;
  for (const auto& v : e.variants) order += v.name + "\n";
  WriteFileAtomically(out + "/variants.txt", order);
  if (!e.sweeps.empty()) WriteFileAtomically(out + "/sweeps.json", SweepsJson(e).dump(2) + "\n");
  const bool tty = isatty(STDERR_FILENO);
  auto progress = [&](const char* what) {
    auto last = std::make_shared<std::string>();
    return [&, what, last](const PoolProgress& p) {
      if (o.quiet) return;
      const std::string line = ProgressLine(p);
      if (tty) std::cerr << "\r" << what << " " << line << std::flush;
      else if (line != *last) std::cerr << what << " " << line << "\n";  // a log: each change once
      *last = line;
    };
  };
  // Both backends run the same jobs and call the same on_done.
  auto run_jobs = [&](std::vector<Job> jobs, const char* phase) {
    if (jobs.empty()) return;
    if (slurm) RunJobsOnSlurm(std::move(jobs), e.slurm, out, phase, progress(phase));
    else RunJobs(std::move(jobs), parallel, progress(phase));
    if (!o.quiet && tty) std::cerr << "\n";
  };

  // 1. Data: one simulated set per seed, and per distinct set of variant
  // scenario keys (skipped when complete).
  std::vector<Job> sims;
  std::vector<std::string>& failures = result.failures;
  auto data_dir = [&](const ExperimentVariant& v, long seed) {
    if (!e.dataset_dir.empty()) return e.dataset_dir;
    return out + "/data/" + (v.data_tag.empty() ? "" : v.data_tag + "/") + "seed_" + std::to_string(seed);
  };
  if (e.dataset_dir.empty()) {
    // A scenario file goes through `kestrel simulate` (the file names its
    // simulator); a bare program gets --seed N -o DIR and its arguments.
    const std::string program = e.scenario_file.empty() ? FindProgram(e.simulator) : KestrelCommand();
    std::set<std::string> tags;
    for (const auto& v : e.variants) {
      if (!tags.insert(v.data_tag).second) continue;
      for (long seed : e.seeds) {
        const std::string dir = data_dir(v, seed);
        if (fs::exists(dir + "/.done")) continue;
        EnsureDirectory(dir);
        Job j;
        j.name = "simulate " + (v.data_tag.empty() ? "" : v.data_tag + " ") + "seed " + std::to_string(seed);
        if (!e.scenario_file.empty()) {
          j.argv = {program, "simulate", e.scenario_file, "-o", dir, "--seed", std::to_string(seed)};
          for (const auto& s : e.scenario_sets) j.argv.insert(j.argv.end(), {"--set", s});
          for (const auto& s : v.scenario_sets) j.argv.insert(j.argv.end(), {"--set", s});
        } else {
          j.argv = {program, "--seed", std::to_string(seed), "-o", dir};
          j.argv.insert(j.argv.end(), e.simulator_args.begin(), e.simulator_args.end());
        }
        j.log_file = dir + "/simulate.log";
        j.status_file = dir + "/.slurm-status.json";
        j.on_done = [dir, name = j.name, &failures](const JobResult& r) {
          if (r.exit_code == 0) WriteFileAtomically(dir + "/.done", "");
          else failures.push_back(name + " " + DescribeFailure(r) + ", see " + dir + "/simulate.log");
        };
        sims.push_back(std::move(j));
      }
    }
    run_jobs(std::move(sims), "simulate");
  }

  // 2. Runs.
  double own_seconds = 0;  // the runs' own wall times, summed
  int ran = 0;
  std::vector<Job> runs;
  int skipped = 0;
  const std::string kestrel = KestrelCommand();
  for (const auto& v : e.variants)
    for (long seed : e.seeds) {
      const std::string dir = out + "/runs/" + v.name + "/seed_" + std::to_string(seed);
      if (fs::exists(dir + "/.done") && fs::exists(dir + "/summary.json")) {
        ++skipped;
        continue;
      }
      if (!fs::exists(data_dir(v, seed) + "/.done") && e.dataset_dir.empty()) continue;  // its simulation failed
      EnsureDirectory(dir);
      config::Node run = v.overrides;
      if (!run.IsMap()) run = config::Node::Map({});
      run.Set("extends", config::Node::Scalar(e.pipeline, {}));
      run.Set("name", config::Node::Scalar(e.name + "_" + v.name + "_seed" + std::to_string(seed), {}));
      const std::string data = e.data_file.empty() ? data_dir(v, seed) : data_dir(v, seed) + "/" + e.data_file;
      SetAtPath(run, e.data_key, config::Node::Scalar(data, {}));
      WriteFileAtomically(dir + "/run.yaml", "# generated by kestrel experiment " + o.file + ": variant " + v.name +
                                                 ", seed " + std::to_string(seed) + "\n" + config::ToYaml(run));
      Job j;
      j.name = v.name + "/seed_" + std::to_string(seed);
      j.argv = {kestrel, "run", dir + "/run.yaml", "-q", "-o", dir};
      j.log_file = dir + "/log.txt";
      j.status_file = dir + "/.slurm-status.json";
      json prov = Provenance(e, j.argv);
      prov["seed"] = seed;
      prov["data"] = data_dir(v, seed);
      prov["backend"] = e.backend;
      j.on_done = [dir, prov, name = j.name, &failures, &own_seconds, &ran](const JobResult& r) mutable {
        if (!r.earlier) {  // the backend's cost counts the runs this command ran
          own_seconds += r.seconds;
          ++ran;
        }
        prov["exit_code"] = r.exit_code == kNoExitStatus ? json() : json(r.exit_code);
        prov["wall_time_s"] = r.seconds;
        prov["where"] = r.where;
        WriteFileAtomically(dir + "/provenance.json", prov.dump(2) + "\n");
        if (r.exit_code == 0) WriteFileAtomically(dir + "/.done", "");
        else
          failures.push_back(name + " " + DescribeFailure(r) +
                             (fs::exists(dir + "/log.txt") ? ", see " + dir + "/log.txt" : std::string()));
      };
      runs.push_back(std::move(j));
    }
  if (skipped) std::cerr << "resuming: " << skipped << " finished run(s) kept\n";
  const auto runs_start = std::chrono::steady_clock::now();
  run_jobs(std::move(runs), "runs");
  const double runs_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - runs_start).count();
  // What the backend cost: the phase's wall time on its slots against the runs' own times.
  std::string timing_note;
  if (ran > 0) {
    const int slots = slurm ? e.slurm.max_parallel : parallel;
    json t{{"backend", e.backend}, {"runs", ran}, {"wall_s", runs_wall}, {"runs_own_s", own_seconds}};
    char b[256];
    std::snprintf(b, sizeof b, "%d run(s) in %.1f s; their own times sum to %.1f s", ran, runs_wall, own_seconds);
    timing_note = b;
    if (slots > 0 && own_seconds > 0) {
      const double overhead = runs_wall * std::min(slots, ran) / own_seconds - 1;
      t["slots"] = slots;
      t["overhead"] = overhead;
      std::snprintf(b, sizeof b, " over %d slot(s): the %s backend adds %.1f %%", std::min(slots, ran), e.backend.c_str(),
                    100 * overhead);
      timing_note += b;
    }
    WriteFileAtomically(out + "/timing.json", t.dump(2) + "\n");
  }

  // 3. Metrics and tables from every run folder (old and new).
  std::vector<RunMetrics> metrics;
  std::vector<std::string> names;
  for (const auto& v : e.variants) {
    names.push_back(v.name);
    for (long seed : e.seeds) {
      const std::string dir = out + "/runs/" + v.name + "/seed_" + std::to_string(seed);
      RunMetrics m = fs::exists(dir + "/.done") ? ReadRunMetrics(dir + "/summary.json", e.body, e.frame) : RunMetrics{};
      m.variant = v.name;
      m.seed = seed;
      metrics.push_back(m);
    }
  }
  result.csv["metrics"] = RunMetricsCsv(metrics, e.frame);
  WriteFileAtomically(out + "/metrics.csv", result.csv["metrics"]);
  EnsureDirectory(out + "/tables");
  std::string rms_md;
  for (const char* which : {"rms", "max"}) {
    const std::string title = std::string(which == std::string("rms") ? "RMS error" : "max error") +
                              " (" + std::to_string(e.seeds.size()) + " seed" + (e.seeds.size() > 1 ? "s" : "") + ")";
    TableSet t = MakeTables(metrics, names, which, e.frame, title);
    WriteFileAtomically(out + "/tables/" + which + ".md", t.markdown);
    WriteFileAtomically(out + "/tables/" + which + ".csv", t.csv);
    result.csv[which] = t.csv;
    WriteFileAtomically(out + "/tables/" + which + ".tex", t.latex);
    if (which == std::string("rms")) rms_md = t.markdown;
    if (!e.baselines.empty()) {  // one table per baseline, one after the other (the CSV: one header)
      TableSet all;
      for (const auto& b : e.baselines) {
        TableSet pt = MakePairedTables(metrics, names, b, which, e.frame, e.confidence);
        all.markdown += (all.markdown.empty() ? "" : "\n") + pt.markdown;
        all.csv += all.csv.empty() ? pt.csv : pt.csv.substr(pt.csv.find('\n') + 1);
        all.latex += (all.latex.empty() ? "" : "\n") + pt.latex;
      }
      const std::string stem = out + "/tables/paired_" + which;
      WriteFileAtomically(stem + ".md", all.markdown);
      WriteFileAtomically(stem + ".csv", all.csv);
      result.csv[std::string("paired_") + which] = all.csv;
      WriteFileAtomically(stem + ".tex", all.latex);
    }
  }

  // 4. Figures.
  std::string figures_note;
  if (e.figures) {
    const std::string script = FiguresScript();
    if (script.empty()) {
      figures_note = "figures skipped: kestrel_figures.py not found";
    } else {
      Job j;
      j.name = "figures";
      j.argv = {"/usr/bin/python3", script, out, "--frame", e.frame};
      j.log_file = out + "/figures.log";
      const int code = RunOneJob(j).exit_code;
      figures_note = code == 0 ? "figures in " + out + "/figures" : "figures failed, see " + out + "/figures.log";
    }
  }

  result.output_dir = out;
  result.variants = names;
  result.seeds = e.seeds;
  result.paired = !e.baselines.empty();
  result.rms_markdown = rms_md;
  result.figures_note = figures_note;
  result.timing_note = timing_note;
  return result;
}

void PrintExperimentReport(const ExperimentResult& r, std::ostream& out, std::ostream& err) {
  out << r.rms_markdown << "\n";
  out << "tables in " << r.output_dir << "/tables (md, csv, tex"
      << (r.paired ? "; paired comparisons in paired_{rms,max}" : "") << "); per-run metrics in "
      << r.output_dir << "/metrics.csv\n";
  if (!r.figures_note.empty()) out << r.figures_note << "\n";
  if (!r.timing_note.empty()) out << r.timing_note << "\n";
  for (const auto& f : r.failures) err << "failed: " << f << "\n";
}

}  // namespace kestrel
