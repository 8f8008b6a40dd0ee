// Helpers shared by Kestrel's own tests: temporary folders, files, and
// running the `kestrel` command.
#pragma once

#include <string>

namespace kestrel::test {

struct CommandResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr together
};

/// Runs a shell command; captures stdout+stderr.
CommandResult RunCommand(const std::string& command);

/// A fresh, empty folder under the system temp dir (removed by the destructor).
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::string& path() const { return path_; }
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

void WriteText(const std::string& path, const std::string& text);
std::string ReadText(const std::string& path);

}  // namespace kestrel::test
