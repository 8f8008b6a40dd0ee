#include "experiment/process_pool.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>

#include <cerrno>
#include <cstring>
#include <map>
#include <thread>

#include "kestrel/error.hpp"

extern char** environ;

namespace kestrel {

namespace {

// fork + exec rather than posix_spawn, for PR_SET_PDEATHSIG: a run (or a
// simulator) dies with the experiment that started it, however that one ends
// (SIGKILL included), instead of running on as an orphan that writes into the
// folder a rerun uses.
pid_t Start(const Job& job) {
  std::vector<char*> argv;
  for (const auto& a : job.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw Error(job.name + ": cannot start " + job.argv[0] + ": " + std::strerror(errno));
  if (pid == 0) {  // the child: async-signal-safe calls only until exec
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the experiment died before the line above
    const int out = ::open(job.log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0) ::_exit(126);
    ::dup2(out, STDOUT_FILENO);
    ::dup2(out, STDERR_FILENO);
    if (out > STDERR_FILENO) ::close(out);
    const int in = ::open("/dev/null", O_RDONLY);
    if (in >= 0 && in != STDIN_FILENO) {
      ::dup2(in, STDIN_FILENO);
      ::close(in);
    }
    ::execve(argv[0], argv.data(), environ);
    const char* what = "cannot start the program: ";
    const char* why = std::strerror(errno);
    (void)!::write(STDERR_FILENO, what, std::strlen(what));
    (void)!::write(STDERR_FILENO, why, std::strlen(why));
    (void)!::write(STDERR_FILENO, "\n", 1);
    ::_exit(127);
  }
  return pid;
}

}  // namespace

/// How often running children are checked for having ended.
constexpr int kPollMs = 10;

int RunJobs(std::vector<Job> jobs, int parallel, const std::function<void(const PoolProgress&)>& progress) {
  PoolProgress p;
  p.total = static_cast<int>(jobs.size());
  std::map<pid_t, std::pair<std::size_t, std::chrono::steady_clock::time_point>> running;
  std::size_t next = 0;
  if (progress) progress(p);
  while (next < jobs.size() || !running.empty()) {
    while (next < jobs.size() && static_cast<int>(running.size()) < std::max(1, parallel)) {
      if (!jobs[next].status_file.empty()) ::unlink(jobs[next].status_file.c_str());
      running[Start(jobs[next])] = {next, std::chrono::steady_clock::now()};
      ++next;
      p.running = static_cast<int>(running.size());
      if (progress) progress(p);
    }
    // Only this pool's own children are waited for (never waitpid(-1): in a process with
    // other threads, e.g. the Python module's, that would reap their subprocesses and make
    // them report success). Polled: a finished run is seen within kPollMs.
    int status = 0;
    pid_t pid = 0;
    for (const auto& [child, info] : running) {
      const pid_t r = waitpid(child, &status, WNOHANG);
      if (r < 0 && errno != EINTR) throw Error(std::string("waiting for runs failed: ") + std::strerror(errno));
      if (r == child) {
        pid = child;
        break;
      }
    }
    if (pid == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(kPollMs));
      continue;
    }
    auto it = running.find(pid);
    const Job& job = jobs[it->second.first];
    JobResult result;
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.second).count();
    result.where = "local";
    running.erase(it);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : (WIFSIGNALED(status) ? -WTERMSIG(status) : -1);
    ++p.done;
    if (result.exit_code != 0) ++p.failed;
    p.running = static_cast<int>(running.size());
    if (job.on_done) job.on_done(result);
    if (progress) progress(p);
  }
  return p.failed;
}

JobResult RunOneJob(const Job& job) {
  JobResult r;
  Job copy = job;
  copy.on_done = [&r](const JobResult& x) { r = x; };
  std::vector<Job> one;
  one.push_back(std::move(copy));
  RunJobs(std::move(one), 1, nullptr);
  return r;
}

std::string DescribeFailure(const JobResult& r) {
  if (r.exit_code == kNoExitStatus)
    return "ended without an exit status" + (r.reason.empty() ? std::string() : " (" + r.reason + ")");
  if (r.exit_code < 0) return "crashed (signal " + std::to_string(-r.exit_code) + ")";
  return "failed (exit " + std::to_string(r.exit_code) + ")";
}

std::string ProgressLine(const PoolProgress& p, int width) {
  const int filled = p.total ? p.done * width / p.total : width;
  std::string bar = "[" + std::string(filled, '#') + std::string(width - filled, '.') + "] ";
  return bar + std::to_string(p.done) + "/" + std::to_string(p.total) + " done, " + std::to_string(p.running) +
         " running, " + std::to_string(p.failed) + " failed";
}

}  // namespace kestrel
