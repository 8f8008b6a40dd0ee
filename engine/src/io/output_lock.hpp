// One run per output folder. `kestrel run` holds an exclusive lock on
// <dir>/.kestrel.lock (flock: released by the kernel however the process
// ends) for as long as it writes there, so that two runs never mix their
// outputs in one folder; the second is refused with the first one's pid.
// Taking the lock also removes temporary files (*.tmp.<pid>) that runs which
// no longer exist left behind when they were killed mid-write.
#pragma once

#include <string>

namespace kestrel {

/// The pid at the end of a name "<...><marker><pid>" (a writer's "<name>.tmp.<pid>",
/// a run's ".kestrel-stage.<pid>"), or -1.
long PidAfter(const std::string& name, const std::string& marker);

/// Whether a process with this pid exists.
bool ProcessAlive(long pid);

class OutputLock {
 public:
  /// Creates `dir` if needed and locks it; throws kestrel::Error naming the
  /// folder and the pid of the run that holds it.
  explicit OutputLock(const std::string& dir);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  /// Temporary files of dead processes removed when the lock was taken.
  int removed_temporaries() const { return removed_; }

 private:
  int fd_ = -1;
  int removed_ = 0;
};

}  // namespace kestrel
