// An experiment file (docs/experiments.md): a base pipeline, named variants
// (overrides), a data set or a simulated scenario with seeds, and what to
// report. Every run is `kestrel run` on a generated pipeline that extends the
// base, so a run is reproducible on its own from its folder.
#pragma once

#include <string>
#include <vector>

#include "config/config_node.hpp"
#include "experiment/sweep.hpp"

namespace kestrel {

struct ExperimentVariant {
  std::string name;
  std::string description;
  config::Node overrides;  ///< a mapping merged over the base pipeline (nested, from dotted keys)
  /// `scenario.<key>` entries of its set (or sweep grid) as "key=value", after
  /// the experiment's scenario.set: the variant simulates its own data.
  std::vector<std::string> scenario_sets;
  /// The data folder's name under OUT/data/ for these scenario_sets ("" when
  /// none: the variant reads the experiment's own data, OUT/data/seed_<n>).
  std::string data_tag;
  std::string sweep;                     ///< the sweep it comes from, or ""
  std::vector<std::string> sweep_values; ///< its value on each of the sweep's axes
};

/// Where the runs of an experiment execute (docs/experiments.md).
struct SlurmSettings {
  std::string partition;             ///< "" : the cluster's default
  std::string time = "00:30:00";     ///< per task (sbatch --time)
  std::string mem = "2G";            ///< per task (sbatch --mem)
  int cpus = 1;                      ///< per task (sbatch --cpus-per-task)
  int max_parallel = 0;              ///< 0: no throttle; else sbatch --array=...%N
  int runs_per_task = 1;             ///< jobs one array task runs one after the other (short runs: fewer tasks)
  std::string account;               ///< sbatch --account, or ""
  std::vector<std::string> extra;    ///< further sbatch arguments, as given
};

struct ExperimentConfig {
  std::string file;
  std::string name;
  std::string pipeline;  ///< absolute path of the base pipeline
  // Data: a fixed folder, or a simulator run once per seed.
  std::string dataset_dir;              ///< absolute; "" when simulated
  std::string simulator;                ///< scenario.program (absolute, or a name found next to kestrel or on PATH)
  std::vector<std::string> simulator_args;  ///< scenario.args
  std::string scenario_file;            ///< scenario.file (absolute): run through `kestrel simulate`
  std::vector<std::string> scenario_sets;   ///< scenario.set as "key.path=value", in file order
  std::vector<long> seeds;              ///< {0} for a fixed data set
  std::string data_key = "data.dir";    ///< the pipeline key that receives the data folder
  /// When set, data_key receives <data folder>/<data_file> instead (e.g. a bag:
  /// data_key: data.file, data_file: uav_ugv.bag).
  std::string data_file;
  std::vector<ExperimentVariant> variants;  ///< hand-written ones, then each sweep's grid points
  std::vector<Sweep> sweeps;
  /// compare.baseline: the variants every other one is compared with, seed by
  /// seed (a table each; none: no paired tables).
  std::vector<std::string> baselines;
  double confidence = 0.95;             ///< of the paired difference's interval
  std::string backend = "local";        ///< local or slurm
  SlurmSettings slurm;
  std::string body = "uav";             ///< whose metrics are reported
  std::string frame = "ned";            ///< axes of the tables: ned (N = y, E = x, D = -z of ENU) or enu
  bool figures = true;
};

/// Reads and validates an experiment file; throws ConfigError with every problem.
ExperimentConfig LoadExperiment(const std::string& file);

/// Sets `value` at a dotted key path in `root`, creating mappings.
void SetAtPath(config::Node& root, const std::string& key_path, const config::Node& value);

}  // namespace kestrel
