// The Slurm backend of `kestrel experiment` (docs/experiments.md, "Running on
// a cluster"): the same jobs as the local process pool, submitted as job
// arrays with sbatch and followed with squeue (and sacct where the cluster
// keeps accounting).
//
// Each array task runs `kestrel slurm-task TASKS.json INDEX`, which runs one
// job on the node, its output in the job's log, and writes the job's result
// to the job's status file; the experiment reads the status files (so the
// output folder must be on a filesystem the nodes share). A task that ends
// without writing one (cancelled, out of time, node lost) is reported with
// the state Slurm gives it. Finished jobs are never run again: a status file
// that says exit 0 counts as done, also after the experiment itself was
// interrupted, and a rerun first waits for the tasks an earlier submission
// still has in the queue.
//
// OUT/slurm/
//   jobs.txt                        every job id submitted, one per line, with its folder
//   <phase>-<k>/tasks.json           the jobs of one array (argv, log, status file)
//   <phase>-<k>/job.sbatch           the batch script
//   <phase>-<k>/task_<i>.out         Slurm's own output of task i
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "experiment/experiment_config.hpp"
#include "experiment/process_pool.hpp"

namespace kestrel {

/// What `kestrel experiment --backend slurm` checks before it submits:
/// sbatch, squeue and scancel on PATH, the output folder absolute and
/// writable. Throws Error when something is missing; returns notes to print
/// (a folder on tmpfs, or under /tmp, that other nodes may not see).
std::vector<std::string> CheckSlurmSetup(const std::string& out);

/// Waits until no task of an earlier submission (OUT/slurm/jobs.txt) is still
/// queued or running, so that a rerun never runs a job twice at once.
void WaitForEarlierSubmissions(const std::string& out, bool quiet);

/// Submits `jobs` (every one with a status_file) as job arrays and follows
/// them until all ended; calls each job's on_done in this process. Jobs whose
/// status file already says exit 0 are not submitted: their on_done is called
/// at once. Returns the number of failed jobs.
int RunJobsOnSlurm(std::vector<Job> jobs, const SlurmSettings& settings, const std::string& out,
                   const std::string& phase, const std::function<void(const PoolProgress&)>& progress);

/// The body of one array task: runs job `index` of `tasks_file` and writes
/// its status file. Returns the job's exit code (for Slurm's accounting).
int SlurmTaskMain(const std::string& tasks_file, long index);

}  // namespace kestrel
