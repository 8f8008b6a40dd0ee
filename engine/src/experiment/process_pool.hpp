// Runs child processes, at most N at a time, each with its output going to a
// log file. A child that fails or crashes is reported; the others go on.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace kestrel {

struct Job {
  std::string name;               ///< for progress and messages
  std::vector<std::string> argv;  ///< argv[0] is the program (a path)
  std::string log_file;           ///< stdout and stderr of the child
  std::function<void(int exit_code)> on_done;  ///< called in the parent; -signal for a crash
};

struct PoolProgress {
  int total = 0, done = 0, running = 0, failed = 0;
};

/// Runs every job with at most `parallel` at once. `progress` is called after
/// each start and finish. Returns the number of failed jobs.
int RunJobs(std::vector<Job> jobs, int parallel, const std::function<void(const PoolProgress&)>& progress);

/// "[#######.......] 12/32 done, 2 running, 1 failed"
std::string ProgressLine(const PoolProgress& p, int width = 30);

}  // namespace kestrel
