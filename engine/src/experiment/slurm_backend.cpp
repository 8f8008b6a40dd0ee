#include "experiment/slurm_backend.hpp"

#include <sys/prctl.h>
#include <sys/vfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "io/atomic_file.hpp"
#include "kestrel/error.hpp"
#include "util/find_program.hpp"

namespace kestrel {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::size_t kMaxArrayTasks = 1000;  // Slurm's default MaxArraySize is 1001
constexpr int kSqueueFailuresAllowed = 12;    // consecutive failed polls before giving up

// How long a task may be gone from the queue without its status file before it
// counts as ended without one: a shared filesystem (NFS) may show a file
// written on another node only after its attribute cache expires (up to 60 s).
double StatusGraceSeconds() {
  const char* v = std::getenv("KESTREL_SLURM_STATUS_GRACE_S");
  const double s = v ? std::atof(v) : 90.0;
  return s >= 0 && s < 86400 ? s : 90.0;
}

struct Captured {
  int code = 0;
  std::string out;  // standard output
  std::string err;  // standard error
};

// Runs a program (argv[0] found next to kestrel or on PATH) and returns what
// it printed, standard output and standard error apart (sbatch and squeue may
// print warnings beside their answer).
Captured Capture(const std::vector<std::string>& argv) {
  Captured c;
  const std::string program = FindProgram(argv[0]);
  std::FILE* err_file = std::tmpfile();  // standard error: to a file, so that neither pipe can fill up
  if (!err_file) throw Error(std::string("cannot create a temporary file: ") + std::strerror(errno));
  int fds[2];
  if (::pipe(fds) != 0) {
    std::fclose(err_file);
    throw Error(std::string("cannot create a pipe: ") + std::strerror(errno));
  }
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args[0] = const_cast<char*>(program.c_str());
  args.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    std::fclose(err_file);
    throw Error("cannot start " + program + ": " + std::strerror(errno));
  }
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    ::dup2(fds[1], STDOUT_FILENO);
    ::dup2(::fileno(err_file), STDERR_FILENO);
    ::close(fds[0]);
    ::close(fds[1]);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  char buf[4096];
  ssize_t n;
  while ((n = ::read(fds[0], buf, sizeof buf)) > 0 || (n < 0 && errno == EINTR))
    if (n > 0) c.out.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::rewind(err_file);
  while (std::size_t k = std::fread(buf, 1, sizeof buf, err_file)) c.err.append(buf, k);
  std::fclose(err_file);
  c.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return c;
}

std::string Trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\r')) s.pop_back();
  return s;
}

std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

double PollSeconds() {
  const char* v = std::getenv("KESTREL_SLURM_POLL_S");
  const double s = v ? std::atof(v) : 5.0;
  return s > 0.05 && s < 3600 ? s : 5.0;
}

void Sleep(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

// The "<job>_<task>" ids squeue lists (queued, running or completing) among
// `job_ids`, and how many run. nullopt-like: ok = false when squeue failed.
struct Queue {
  bool ok = false;
  std::string error;
  std::set<std::string> tasks;
  int running = 0;
  std::map<std::string, std::string> stuck;  ///< pending tasks that Slurm will never start, with the reason
};

// Pending reasons that do not clear by waiting: the request is above a limit
// or names something that does not exist.
bool NeverStarts(const std::string& reason) {
  for (const char* r : {"PartitionTimeLimit", "PartitionNodeLimit", "BadConstraints", "InvalidAccount", "InvalidQOS",
                        "DependencyNeverSatisfied", "PartitionDown", "PartitionInactive", "QOSMaxWallDurationPerJobLimit",
                        "AssocMaxWallDurationPerJobLimit", "QOSMaxMemoryPerJob", "AssocGrpMemLimit", "QOSMaxCpuPerJobLimit"})
    if (reason == r) return true;
  return false;
}

Queue Squeue(const std::vector<std::string>& job_ids) {
  Queue q;
  if (job_ids.empty()) {
    q.ok = true;
    return q;
  }
  std::string list;
  for (const auto& id : job_ids) list += (list.empty() ? "" : ",") + id;
  const Captured c = Capture({"squeue", "--noheader", "--array", "--jobs=" + list, "--format=%i|%T|%r"});
  if (c.code != 0) {
    // Jobs that ended long enough ago are unknown to squeue: nothing is queued.
    if (c.err.find("Invalid job id") != std::string::npos) {
      q.ok = true;
      return q;
    }
    q.error = Trim(c.err.empty() ? c.out : c.err);
    return q;
  }
  q.ok = true;
  std::istringstream in(c.out);
  std::string line;
  while (std::getline(in, line)) {  // "<job>_<task>|<state>|<reason>"
    const std::size_t a = line.find('|');
    const std::size_t b = a == std::string::npos ? a : line.find('|', a + 1);
    if (b == std::string::npos) continue;
    const std::string id = line.substr(0, a), state = line.substr(a + 1, b - a - 1), reason = Trim(line.substr(b + 1));
    q.tasks.insert(id);
    if (state == "RUNNING") ++q.running;
    if (state == "PENDING" && NeverStarts(reason)) q.stuck[id] = reason;
  }
  return q;
}

// Slurm's state of a task that ended without a status file, where accounting exists.
std::string SacctState(const std::string& task) {
  try {
    const Captured c = Capture({"sacct", "--noheader", "--parsable2", "--allocations", "--jobs=" + task, "--format=State"});
    const std::string s = Trim(c.out.substr(0, c.out.find('\n')));
    if (c.code == 0 && !s.empty()) return s;
  } catch (const Error&) {
  }
  return "";
}

bool ReadStatus(const std::string& file, JobResult* r) {
  std::ifstream in(file);
  if (!in) return false;
  try {
    const json j = json::parse(in);
    r->exit_code = j.at("exit_code").get<int>();
    r->seconds = j.at("seconds").get<double>();
    r->where = j.value("where", "slurm");
    return true;
  } catch (const json::exception&) {
    return false;  // being written: atomic renames make this rare; read again next poll
  }
}

std::vector<std::string> EarlierJobIds(const std::string& out) {
  std::vector<std::string> ids;
  std::ifstream in(out + "/slurm/jobs.txt");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string id;
    if (ls >> id) ids.push_back(id);
  }
  return ids;
}

}  // namespace

std::vector<std::string> CheckSlurmSetup(const std::string& out) {
  for (const char* p : {"sbatch", "squeue", "scancel"}) {
    try {
      FindProgram(p);
    } catch (const Error& e) {
      throw Error(std::string("--backend slurm needs the Slurm commands sbatch, squeue and scancel (Debian package "
                              "slurm-client) on PATH: ") + e.what());
    }
  }
  if (!fs::path(out).is_absolute()) throw Error("the Slurm backend needs an absolute output folder, found " + out);
  // sbatch reads #SBATCH lines split at white space, and expands % in --output.
  if (out.find_first_of(" \t\n%'\"\\") != std::string::npos)
    throw Error("the Slurm backend needs an output folder whose path has no spaces, quotes, backslashes or %: " + out);
  if (::access(out.c_str(), W_OK) != 0)
    throw Error("the output folder " + out + " is not writable: " + std::strerror(errno));
  std::vector<std::string> notes;
  struct statfs st {};
  if (::statfs(out.c_str(), &st) == 0) {
    const auto type = static_cast<unsigned long>(st.f_type);
    if (type == 0x01021994UL || type == 0x858458f6UL)  // tmpfs, ramfs
      notes.push_back(out + " is on a RAM filesystem (tmpfs) that only this machine sees: the tasks must run here "
                            "(a single-node cluster), or give -o a folder on a filesystem the nodes share");
    else if (type == 0x794c7630UL)  // overlayfs (a container's root)
      notes.push_back(out + " is on a container's overlay filesystem: other nodes cannot see it unless it is mounted "
                            "there too");
  }
  if (out.rfind("/tmp/", 0) == 0)
    notes.push_back(out + " is under /tmp, which is usually local to each node");
  notes.push_back("the tasks run " + KestrelCommand() + " and write into " + out +
                  ": both must be at these paths on every node (a shared filesystem)");
  return notes;
}

void WaitForEarlierSubmissions(const std::string& out, bool quiet) {
  const auto ids = EarlierJobIds(out);
  if (ids.empty()) return;
  bool said = false;
  int failures = 0;
  while (true) {
    const Queue q = Squeue(ids);
    if (!q.ok) {
      if (++failures >= kSqueueFailuresAllowed)
        throw Error("squeue failed " + std::to_string(failures) + " times in a row (" + q.error + "), so it cannot tell "
                    "whether the tasks of earlier Slurm submissions (" + out + "/slurm/jobs.txt) still run: check that "
                    "squeue reaches the cluster (SLURM_CONF), or scancel those jobs and remove the file");
      Sleep(PollSeconds());
      continue;
    }
    failures = 0;
    if (q.tasks.empty()) return;
    if (!said && !quiet)
      std::cerr << "waiting for " << q.tasks.size() << " task(s) of earlier Slurm submissions (" << out
                << "/slurm/jobs.txt) to end before submitting again\n";
    said = true;
    Sleep(PollSeconds());
  }
}

int RunJobsOnSlurm(std::vector<Job> jobs, const SlurmSettings& settings, const std::string& out,
                   const std::string& phase, const std::function<void(const PoolProgress&)>& progress) {
  PoolProgress p;
  p.total = static_cast<int>(jobs.size());
  // Jobs an earlier (interrupted) experiment saw to the end are done.
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (jobs[i].status_file.empty()) throw Error("internal: job " + jobs[i].name + " has no status file");
    JobResult r;
    if (ReadStatus(jobs[i].status_file, &r) && r.exit_code == 0) {
      ++p.done;
      r.earlier = true;
      if (jobs[i].on_done) jobs[i].on_done(r);
      continue;
    }
    fs::remove(jobs[i].status_file);
    todo.push_back(i);
  }
  if (progress) progress(p);
  if (todo.empty()) return 0;

  const std::string kestrel = KestrelCommand();
  EnsureDirectory(out + "/slurm");
  struct Task {
    std::size_t job;
    std::string id;    // "<job id>_<index>"
    std::string slurm_out;
    std::optional<std::chrono::steady_clock::time_point> gone_since;  // left the queue, no status file yet
    bool ended = false;
  };
  std::vector<Task> tasks;
  std::vector<std::string> job_ids;
  int chunk_no = 0;
  // A task runs `per` jobs one after the other (slurm.runs_per_task): fewer,
  // longer tasks when the runs are short, so that Slurm's start-up of each
  // task (about a second) is a small part of its time.
  const std::size_t per = static_cast<std::size_t>(std::max(1, settings.runs_per_task));
  for (std::size_t first = 0; first < todo.size(); first += kMaxArrayTasks * per) {
    const std::size_t njobs = std::min(kMaxArrayTasks * per, todo.size() - first);
    const std::size_t count = (njobs + per - 1) / per;  // array tasks
    std::string dir;
    do dir = out + "/slurm/" + phase + "-" + std::to_string(++chunk_no);
    while (fs::exists(dir));
    EnsureDirectory(dir);
    json list = json::array();
    for (std::size_t k = 0; k < njobs; ++k) {
      const Job& j = jobs[todo[first + k]];
      list.push_back({{"name", j.name}, {"argv", j.argv}, {"log", j.log_file}, {"status", j.status_file}});
    }
    WriteFileAtomically(dir + "/tasks.json", json{{"runs_per_task", per}, {"jobs", list}}.dump(1) + "\n");
    std::string script = "#!/bin/sh\n";
    auto opt = [&](const std::string& o) { script += "#SBATCH " + o + "\n"; };
    opt("--job-name=kestrel-" + phase);
    opt("--array=0-" + std::to_string(count - 1) +
        (settings.max_parallel > 0 ? "%" + std::to_string(settings.max_parallel) : std::string()));
    opt("--ntasks=1");
    opt("--cpus-per-task=" + std::to_string(settings.cpus));
    opt("--time=" + settings.time);
    opt("--mem=" + settings.mem);
    opt("--output=" + dir + "/task_%a.out");
    opt("--chdir=" + out);
    if (!settings.partition.empty()) opt("--partition=" + settings.partition);
    if (!settings.account.empty()) opt("--account=" + settings.account);
    for (const auto& x : settings.extra) opt(x);
    script += "# one task per job of tasks.json: kestrel runs it and writes its status file\n";
    script += "exec " + ShellQuote(kestrel) + " slurm-task " + ShellQuote(dir + "/tasks.json") + " \"$SLURM_ARRAY_TASK_ID\"\n";
    WriteFileAtomically(dir + "/job.sbatch", script);
    const Captured c = Capture({"sbatch", "--parsable", dir + "/job.sbatch"});
    // --parsable: "<id>" or "<id>;<cluster>" on the last line of standard output.
    std::string last;
    {
      std::istringstream lines(c.out);
      for (std::string l; std::getline(lines, l);)
        if (!Trim(l).empty()) last = Trim(l);
    }
    const std::string id = last.substr(0, last.find(';'));
    const bool is_id = !id.empty() && id.find_first_not_of("0123456789") == std::string::npos;
    if (is_id) {  // recorded first, so that a rerun waits for it whatever comes next
      std::ofstream jl(out + "/slurm/jobs.txt", std::ios::app);
      jl << id << " " << dir << "\n";
    }
    if (c.code != 0 || !is_id)
      throw Error("sbatch " + dir + "/job.sbatch failed (exit " + std::to_string(c.code) + "): " +
                  Trim(c.err + c.out));
    job_ids.push_back(id);
    for (std::size_t k = 0; k < njobs; ++k)
      tasks.push_back({todo[first + k], id + "_" + std::to_string(k / per), dir + "/task_" + std::to_string(k / per) + ".out"});
  }

  int failures = 0;
  std::size_t open = tasks.size();
  while (open > 0) {
    Sleep(PollSeconds());
    for (auto& t : tasks) {  // status files first: a task that wrote one is done, whatever squeue says
      if (t.ended) continue;
      JobResult r;
      if (!ReadStatus(jobs[t.job].status_file, &r)) continue;
      t.ended = true;
      --open;
      ++p.done;
      if (r.exit_code != 0) ++p.failed;
      if (jobs[t.job].on_done) jobs[t.job].on_done(r);
    }
    const Queue q = Squeue(job_ids);
    if (!q.ok) {
      if (++failures >= kSqueueFailuresAllowed)
        throw Error("squeue failed " + std::to_string(failures) + " times in a row (" + q.error +
                    "); the submitted tasks may still run: run the same command again to wait for them and collect "
                    "their results");
      continue;
    }
    failures = 0;
    p.running = q.running;
    if (!q.stuck.empty()) {  // Slurm will never start these: say why rather than wait forever
      for (const auto& id : job_ids) Capture({"scancel", id});
      const auto& [task, reason] = *q.stuck.begin();
      throw Error("Slurm will not start task " + task + " (" + std::to_string(q.stuck.size()) +
                  " task(s) pending with reason " + reason +
                  ": a request above the partition's or account's limits, or one that names what does not exist); "
                  "the submitted arrays were cancelled. Change slurm: in the experiment file (time, mem, cpus, "
                  "partition, account) and run the same command again");
    }
    const auto now = std::chrono::steady_clock::now();
    for (auto& t : tasks) {
      if (t.ended || q.tasks.count(t.id)) {
        t.gone_since.reset();
        continue;
      }
      if (!t.gone_since) t.gone_since = now;
      if (std::chrono::duration<double>(now - *t.gone_since).count() < StatusGraceSeconds()) continue;
      const std::string state = SacctState(t.id);
      if (state == "PENDING" || state == "RUNNING" || state == "COMPLETING" || state == "REQUEUED" ||
          state == "SUSPENDED" || state == "CONFIGURING") {
        t.gone_since.reset();  // accounting says it is still in the system
        continue;
      }
      JobResult r;
      if (ReadStatus(jobs[t.job].status_file, &r)) continue;  // it came after all: taken at the next poll
      // Gone from the queue and no status file: cancelled, out of time, or its node failed.
      r.exit_code = kNoExitStatus;
      r.where = "slurm " + t.id;
      if (state.rfind("COMPLETED", 0) == 0)
        r.reason = "Slurm says COMPLETED, but its status file " + jobs[t.job].status_file +
                   " is not there: is the output folder on a filesystem the nodes share?";
      else
        r.reason = "Slurm task " + t.id + " left the queue " +
                   (state.empty() ? std::string("without finishing: cancelled, out of time or its node lost (the "
                                                "cluster keeps no accounting to say which)")
                                  : "as " + state) +
                   "; Slurm's output: " + t.slurm_out;
      t.ended = true;
      --open;
      ++p.done;
      ++p.failed;
      if (jobs[t.job].on_done) jobs[t.job].on_done(r);
    }
    if (progress) progress(p);
  }
  p.running = 0;
  if (progress) progress(p);
  return p.failed;
}

int SlurmTaskMain(const std::string& tasks_file, long index) {
  std::ifstream in(tasks_file);
  if (!in) throw Error(tasks_file + ": cannot read the task list");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception& e) {
    throw Error(tasks_file + ": not a task list: " + e.what());
  }
  if (!doc.is_object() || !doc.contains("jobs") || !doc["jobs"].is_array() || !doc.contains("runs_per_task") ||
      !doc["runs_per_task"].is_number_unsigned() || doc["runs_per_task"].get<std::size_t>() < 1)
    throw Error(tasks_file + ": not a task list ({runs_per_task, jobs: [...]})");
  const json& list = doc["jobs"];
  const std::size_t per = doc["runs_per_task"].get<std::size_t>();
  if (index < 0 || static_cast<std::size_t>(index) * per >= list.size())
    throw Error(tasks_file + ": no task " + std::to_string(index) + " (the list has " + std::to_string(list.size()) +
                " jobs, " + std::to_string(per) + " a task)");
  char host[256] = "";
  ::gethostname(host, sizeof host - 1);
  const char* array_job = std::getenv("SLURM_ARRAY_JOB_ID");
  int worst = 0;
  const std::size_t first = static_cast<std::size_t>(index) * per;
  for (std::size_t k = first; k < list.size() && k < first + per; ++k) {
    const json& t = list[k];
    Job job;
    try {
      job.name = t.at("name").get<std::string>();
      job.argv = t.at("argv").get<std::vector<std::string>>();
      job.log_file = t.at("log").get<std::string>();
      job.status_file = t.at("status").get<std::string>();
    } catch (const json::exception& e) {
      throw Error(tasks_file + ": job " + std::to_string(k) + ": " + e.what());
    }
    if (job.argv.empty()) throw Error(tasks_file + ": job " + std::to_string(k) + " has no command");
    JobResult r = RunOneJob(job);
    r.where = "slurm " + std::string(array_job ? array_job : "?") + "_" + std::to_string(index) + " on " + host;
    WriteFileAtomically(job.status_file,
                        json{{"exit_code", r.exit_code}, {"seconds", r.seconds}, {"where", r.where}}.dump() + "\n");
    const int code = r.exit_code >= 0 ? std::min(r.exit_code, 255) : 128 + std::min(-r.exit_code, 127);
    if (code != 0) worst = code;  // the task's status in Slurm: the last failure, if any
  }
  return worst;
}

}  // namespace kestrel
