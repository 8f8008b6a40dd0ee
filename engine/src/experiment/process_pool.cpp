#include "experiment/process_pool.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>

#include "kestrel/error.hpp"

extern char** environ;

namespace kestrel {

namespace {

pid_t Start(const Job& job) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, job.log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> argv;
  for (const auto& a : job.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw Error(job.name + ": cannot start " + job.argv[0] + ": " + std::strerror(rc));
  return pid;
}

}  // namespace

int RunJobs(std::vector<Job> jobs, int parallel, const std::function<void(const PoolProgress&)>& progress) {
  PoolProgress p;
  p.total = static_cast<int>(jobs.size());
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  if (progress) progress(p);
  while (next < jobs.size() || !running.empty()) {
    while (next < jobs.size() && static_cast<int>(running.size()) < std::max(1, parallel)) {
      running[Start(jobs[next])] = next;
      ++next;
      p.running = static_cast<int>(running.size());
      if (progress) progress(p);
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw Error(std::string("waiting for runs failed: ") + std::strerror(errno));
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const Job& job = jobs[it->second];
    running.erase(it);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : (WIFSIGNALED(status) ? -WTERMSIG(status) : -1);
    ++p.done;
    if (code != 0) ++p.failed;
    p.running = static_cast<int>(running.size());
    if (job.on_done) job.on_done(code);
    if (progress) progress(p);
  }
  return p.failed;
}

std::string ProgressLine(const PoolProgress& p, int width) {
  const int filled = p.total ? p.done * width / p.total : width;
  std::string bar = "[" + std::string(filled, '#') + std::string(width - filled, '.') + "] ";
  return bar + std::to_string(p.done) + "/" + std::to_string(p.total) + " done, " + std::to_string(p.running) +
         " running, " + std::to_string(p.failed) + " failed";
}

}  // namespace kestrel
