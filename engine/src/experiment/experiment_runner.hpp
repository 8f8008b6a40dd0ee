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

#include <string>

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

/// Returns the process exit code: 0 when every run succeeded, 3 when some failed.
/// With the Slurm backend the runs go through sbatch (experiment/slurm_backend.hpp).
int RunExperiment(const ExperimentOptions& options);

}  // namespace kestrel
