#include "io/output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <string>

#include "io/atomic_file.hpp"
#include "kestrel/error.hpp"

namespace kestrel {
namespace fs = std::filesystem;

long PidAfter(const std::string& name, const std::string& marker) {
  const auto at = name.rfind(marker);
  if (at == std::string::npos) return -1;
  const std::string digits = name.substr(at + marker.size());
  if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::stol(digits);
}

bool ProcessAlive(long pid) { return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM; }

OutputLock::OutputLock(const std::string& dir) {
  EnsureDirectory(dir);
  const std::string path = (fs::path(dir) / ".kestrel.lock").string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error(path + ": cannot open the output folder's lock: " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char buf[32] = {0};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK) {
      std::string who = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
      while (!who.empty() && (who.back() == '\n' || who.back() == ' ')) who.pop_back();
      throw Error(dir + ": the output folder is in use by another kestrel run" +
                  (who.empty() ? std::string() : " (pid " + who + ")") +
                  "; give this run its own folder (-o DIR) or wait until that one has finished");
    }
    throw Error(path + ": cannot lock the output folder: " + std::strerror(err));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    // The lock holds without the pid; only the message of a refused run is poorer.
  }
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const long owner = PidAfter(e.path().filename().string(), ".tmp.");
    if (owner <= 0 || owner == ::getpid() || ProcessAlive(owner)) continue;
    if (fs::remove(e.path(), ec)) ++removed_;
  }
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

}  // namespace kestrel
