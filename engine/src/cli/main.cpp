// kestrel: run pipelines, validate them, list plugins, simulate scenarios, run experiments.
#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <iostream>

#include "cli/commands.hpp"
#include "experiment/experiment_runner.hpp"
#include "experiment/slurm_backend.hpp"
#include "kestrel/error.hpp"

#ifndef KESTREL_VERSION
#define KESTREL_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("kestrel"));
  spdlog::set_pattern("[%H:%M:%S] %v");
  CLI::App app{"Kestrel: configuration-driven sensor fusion on factor graphs"};
  app.require_subcommand(1);
  app.set_version_flag("--version", KESTREL_VERSION);

  kestrel::cli::RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "run a pipeline and write its outputs");
  run_cmd->add_option("pipeline", run.pipeline, "pipeline YAML file")->required();
  run_cmd->add_option("--set", run.overrides, "override a value: key.path=value (YAML value)");
  run_cmd->add_option("-o,--output", run.output_dir, "output folder (instead of outputs.dir)");
  run_cmd->add_flag("-q,--quiet", run.quiet, "print only where the outputs went (and health findings)");
  run_cmd->add_flag("--strict", run.strict, "health warnings fail the run (exit status 5); a diverged estimate always does (3)");

  kestrel::cli::RunOptions check;
  auto* val_cmd = app.add_subcommand("validate", "check a pipeline without running it");
  val_cmd->add_option("pipeline", check.pipeline, "pipeline YAML file")->required();
  val_cmd->add_option("--set", check.overrides, "override a value: key.path=value");

  std::string plugins_pipeline, describe;
  auto* plug_cmd = app.add_subcommand("plugins", "list every plugin found, with its parameters");
  plug_cmd->add_option("--pipeline", plugins_pipeline, "also search this pipeline's plugin_paths");
  plug_cmd->add_option("--describe", describe, "print one plugin's parameters");
  std::string markdown_dir;
  plug_cmd->add_option("--markdown", markdown_dir, "write <dir>/<plugin>.md for every bundled plugin");

  std::string schema_pipeline, schema_output;
  auto* schema_cmd = app.add_subcommand("schema", "write the JSON Schema of the pipeline DSL, with every plugin found");
  schema_cmd->add_option("--pipeline", schema_pipeline, "also search this pipeline's plugin_paths");
  schema_cmd->add_option("-o,--output", schema_output, "file to write (default: standard output)");

  kestrel::cli::SimulateOptions sim;
  auto* sim_cmd = app.add_subcommand("simulate", "run a scenario file's simulator program: simulated data for a pipeline");
  sim_cmd->add_option("scenario", sim.scenario, "scenario YAML file (kestrel_scenario: 1, simulator: PROGRAM)")->required();
  sim_cmd->add_option("-o,--output", sim.output_dir, "output folder (written by the simulator)")->required();
  auto* seed_opt = sim_cmd->add_option("--seed", sim.seed, "random seed (instead of the file's seed:)");
  sim_cmd->add_option("--set", sim.overrides, "override a scenario value: key.path=value (YAML value)");
  sim_cmd->add_flag("--csv", sim.csv, "also write CSV files (--set output.csv=true)");

  kestrel::ExperimentOptions exp;
  auto* exp_cmd = app.add_subcommand("experiment", "run an experiment: variants x seeds, tables and figures");
  exp_cmd->add_option("experiment", exp.file, "experiment YAML file")->required();
  exp_cmd->add_option("-j,--jobs", exp.parallel, "runs in parallel (default: the number of cores)");
  exp_cmd->add_option("-o,--output", exp.output_dir, "output folder (default results/<name>)");
  exp_cmd->add_flag("-q,--quiet", exp.quiet, "no progress bar");
  exp_cmd->add_option("--seeds", exp.seeds, "run seeds 1..N instead of the file's seeds (simulated scenarios)")
      ->check(CLI::PositiveNumber);
  exp_cmd->add_option("--backend", exp.backend, "where the runs execute: local (default) or slurm (sbatch job arrays)")
      ->check(CLI::IsMember({"local", "slurm"}));
  exp_cmd->add_option("--partition", exp.partition, "Slurm partition (instead of the file's slurm.partition)");
  exp_cmd->add_option("--max-parallel", exp.max_parallel, "Slurm: at most N tasks at once (sbatch --array=...%N)")
      ->check(CLI::Range(1, 100000));
  exp_cmd->add_option("--runs-per-task", exp.runs_per_task, "Slurm: runs one array task runs one after the other")
      ->check(CLI::Range(1, 1000));

  // The body of one Slurm array task (experiment/slurm_backend.hpp); not for people.
  std::string task_file;
  long task_index = -1;
  auto* task_cmd = app.add_subcommand("slurm-task", "")->group("");
  task_cmd->add_option("tasks", task_file, "tasks.json")->required();
  task_cmd->add_option("index", task_index, "task index")->required();

  CLI11_PARSE(app, argc, argv);
  sim.has_seed = seed_opt->count() > 0;
  try {
    if (*sim_cmd) return kestrel::cli::Simulate(sim);
    if (*run_cmd) return kestrel::cli::Run(run);
    if (*val_cmd) return kestrel::cli::Validate(check);
    if (*exp_cmd) {
      const kestrel::ExperimentResult r = kestrel::RunExperiment(exp);
      kestrel::PrintExperimentReport(r, std::cout, std::cerr);
      return r.exit_code();
    }
    if (*task_cmd) return kestrel::SlurmTaskMain(task_file, task_index);
    if (*schema_cmd) return kestrel::cli::WriteSchema(schema_pipeline, schema_output);
    if (*plug_cmd && !markdown_dir.empty()) return kestrel::cli::WritePluginMarkdown(markdown_dir);
    if (*plug_cmd) return kestrel::cli::ListPlugins(plugins_pipeline, describe);
  } catch (const kestrel::ConfigError& e) {
    std::cerr << e.what() << "\n"
              << e.diagnostics().size() << " configuration error"
              << (e.diagnostics().size() == 1 ? "" : "s") << "\n";
    return 1;
  } catch (const kestrel::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 4;
  }
  return 2;
}
