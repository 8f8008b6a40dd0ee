// kestrel simulate SCENARIO -o OUT [--seed N] [--set key.path=value]... [--csv]:
// finds the scenario's simulator program and runs it with the same arguments
// (docs/pipeline.md, "kestrel simulate"), returning its exit status.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>

#include "cli/commands.hpp"
#include "experiment/scenario_file.hpp"
#include "kestrel/error.hpp"

extern char** environ;

namespace kestrel::cli {

int Simulate(const SimulateOptions& o) {
  std::vector<std::string> overrides = o.overrides;
  if (o.csv) overrides.push_back("output.csv=true");
  const ScenarioFile scenario = LoadScenarioFile(o.scenario, overrides);

  std::vector<std::string> argv = {scenario.program, o.scenario, "-o", o.output_dir};
  if (o.has_seed) argv.insert(argv.end(), {"--seed", std::to_string(o.seed)});
  for (const auto& s : overrides) argv.insert(argv.end(), {"--set", s});
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);

  // As system() does: while the simulator runs, an interrupt from the
  // terminal goes to it (same process group) and kestrel waits for its status.
  struct sigaction ignore {}, old_int {}, old_quit {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  sigaction(SIGINT, &ignore, &old_int);
  sigaction(SIGQUIT, &ignore, &old_quit);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGQUIT);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);
  std::cout.flush();
  std::cerr.flush();
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, scenario.program.c_str(), nullptr, &attr, cargv.data(), environ);
  posix_spawnattr_destroy(&attr);
  int status = 0;
  int waited = 0;
  if (rc == 0) {
    while ((waited = waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
    }
  }
  const int wait_errno = errno;
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGQUIT, &old_quit, nullptr);
  if (rc != 0) throw Error("cannot start the simulator " + scenario.program + ": " + std::strerror(rc));
  if (waited < 0) throw Error("waiting for the simulator " + scenario.program + " failed: " + std::strerror(wait_errno));
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    std::cerr << "error: the simulator " << scenario.program << " was killed by signal " << sig << " ("
              << strsignal(sig) << ")\n";
    return 128 + sig;
  }
  throw Error("the simulator " + scenario.program + " ended without an exit status");
}

}  // namespace kestrel::cli
