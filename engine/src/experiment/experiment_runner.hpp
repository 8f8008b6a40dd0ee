// `kestrel experiment`: simulate each seed (when the experiment has a
// scenario), run every variant on every seed in parallel processes, each in
// its own folder with provenance, resume what an interrupted experiment left,
// then write the tables (and figures).
//
// OUT/
//   experiment.yaml                  a copy of the experiment file
//   scenario.resolved.yaml           with scenario.file: the scenario after extends and scenario.set
//   variants.txt                     variant order, one per line
//   data/seed_<n>/                   simulated data (simulate.log; .done when complete)
//   data/<scenario keys>/seed_<n>/   the data of variants that set scenario keys
//   runs/<variant>/seed_<n>/         run.yaml (extends the base pipeline), kestrel's outputs,
//                                    log.txt, provenance.json, .done when the run succeeded
//   metrics.csv                      one row per run
//   sweeps.json                      the sweeps' axes and grid points (for the figures), when there are sweeps
//   tables/{rms,max}.{md,csv,tex}
//   tables/paired_{rms,max}.{md,csv,tex}  with compare.baseline: every variant against each baseline, seed by seed
//   slurm/                           the Slurm backend's submissions
//   figures/                         scripts/kestrel_figures.py (matplotlib), when enabled
#pragma once

#include <iosfwd>
#include <map>
#include <string>
#include <vector>

namespace kestrel {

struct ExperimentOptions {
  std::string file;
  std::string output_dir;  ///< default results/<name>
  int parallel = 0;        ///< 0: the number of cores
  bool quiet = false;
  /// > 0: seeds 1..seeds instead of the file's `seeds:` (simulated scenarios only).
  long seeds = 0;
  std::string backend;       ///< "" : the file's backend: (default local); local or slurm
  std::string partition;     ///< --partition: overrides slurm.partition
  int max_parallel = 0;      ///< --max-parallel: overrides slurm.max_parallel
  int runs_per_task = 0;     ///< --runs-per-task: overrides slurm.runs_per_task
};

/// What an experiment produced (everything is also in its output folder).
struct ExperimentResult {
  std::string output_dir;                    ///< absolute
  std::vector<std::string> variants;         ///< in the file's order
  std::vector<long> seeds;
  /// The CSV text of every table written under OUT/: "metrics" (metrics.csv),
  /// "rms", "max" (tables/*.csv) and, with compare.baseline, "paired_rms", "paired_max".
  std::map<std::string, std::string> csv;
  bool paired = false;                       ///< compare.baseline: the paired tables were written
  std::string rms_markdown;                  ///< tables/rms.md
  std::string figures_note, timing_note;     ///< "" when none
  std::vector<std::string> failures;         ///< one line per failed simulation or run
  /// The process exit code: 0 when every run succeeded, 3 when some failed.
  int exit_code() const { return failures.empty() ? 0 : 3; }
};

/// Runs the experiment. With the Slurm backend the runs go through sbatch
/// (experiment/slurm_backend.hpp). Failed runs are results (failures);
/// configuration problems throw kestrel::Error.
ExperimentResult RunExperiment(const ExperimentOptions& options);

/// What `kestrel experiment` prints at the end: the RMS table, where the
/// tables went, the figures and timing notes (to `out`), the failures (to `err`).
void PrintExperimentReport(const ExperimentResult& result, std::ostream& out, std::ostream& err);

}  // namespace kestrel
