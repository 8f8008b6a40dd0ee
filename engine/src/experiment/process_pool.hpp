// Runs child processes, at most N at a time, each with its output going to a
// log file. A child that fails or crashes is reported; the others go on.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace kestrel {

/// How a job ended, wherever it ran.
struct JobResult {
  int exit_code = 0;     ///< -signal for a crash; kNoExitStatus when it ended without one
  double seconds = 0;    ///< the job's own wall time, from its start (not from when it was queued)
  std::string where;     ///< "local", or the Slurm task and node ("slurm 123_4 on node1")
  std::string reason;    ///< why there is no exit status (Slurm: CANCELLED, TIMEOUT, ...), else ""
  bool earlier = false;  ///< run by an earlier command (its status file found), not by this one
};
constexpr int kNoExitStatus = -1000;

struct Job {
  std::string name;               ///< for progress and messages
  std::vector<std::string> argv;  ///< argv[0] is the program (a path)
  std::string log_file;           ///< stdout and stderr of the child
  /// Where a batch-system task writes its JobResult (experiment/slurm_backend.hpp);
  /// the local pool removes it before it starts the job, so that no older result stands for this run.
  std::string status_file;
  std::function<void(const JobResult&)> on_done;  ///< called in the parent (the experiment)
};

struct PoolProgress {
  int total = 0, done = 0, running = 0, failed = 0;
};

/// Runs every job with at most `parallel` at once. `progress` is called after
/// each start and finish. Returns the number of failed jobs.
int RunJobs(std::vector<Job> jobs, int parallel, const std::function<void(const PoolProgress&)>& progress);

/// Runs one job in this process's child and waits for it (a batch-system task's body).
JobResult RunOneJob(const Job& job);

/// "failed (exit 1)", "crashed (signal 9)", "ended without an exit status (CANCELLED)"
std::string DescribeFailure(const JobResult& r);

/// "[#######.......] 12/32 done, 2 running, 1 failed"
std::string ProgressLine(const PoolProgress& p, int width = 30);

}  // namespace kestrel
