#include "util/find_program.hpp"

#include <unistd.h>

#include <boost/dll/runtime_symbol_info.hpp>
#include <cstdlib>
#include <filesystem>

#include "kestrel/error.hpp"

namespace kestrel {
namespace fs = std::filesystem;

namespace {
bool Executable(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}
}  // namespace

std::string ExecutablePath() { return boost::dll::program_location().string(); }

// Resolved on disk: the loader may report the library as reached through a
// relative RPATH (<prefix>/lib/python3/dist-packages/kestrel/../../../libkestrel.so.0),
// and a ".." after a symlinked folder (a package linked into a virtualenv) is
// not the text's parent.
std::string EngineLibraryPath() {
  std::error_code ec;
  const fs::path reported = boost::dll::this_line_location().string();
  const fs::path real = fs::weakly_canonical(reported, ec);
  return (ec ? reported.lexically_normal() : real).string();
}

std::string EngineProgramDir() {
  const fs::path exe = ExecutablePath();
  if (exe.filename() == "kestrel") return exe.parent_path().string();
  fs::path prefix = fs::path(EngineLibraryPath()).parent_path();
  for (const auto& part : fs::path(KESTREL_LIBDIR))
    if (!part.empty() && part != ".") prefix = prefix.parent_path();
  return (prefix / KESTREL_BINDIR).lexically_normal().string();
}

std::string KestrelCommand() {
  const fs::path exe = ExecutablePath();
  if (exe.filename() == "kestrel") return exe.string();
  const fs::path command = fs::path(EngineProgramDir()) / "kestrel";
  if (!Executable(command))
    throw Error("the kestrel command is not beside the engine library " + EngineLibraryPath() + " (expected " +
                command.string() + ")");
  return command.string();
}

std::vector<std::string> ProgramSearchPath() {
  std::vector<std::string> dirs = {EngineProgramDir()};
  if (const char* path = std::getenv("PATH")) {
    const std::string p = path;
    std::size_t start = 0;
    while (start <= p.size()) {
      const std::size_t colon = p.find(':', start);
      std::string dir = p.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
      dirs.push_back(dir.empty() ? "." : dir);  // an empty entry is the working directory
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
  }
  return dirs;
}

std::string FindProgram(const std::string& name) {
  if (name.empty()) throw Error("no program given");
  if (name.find('/') != std::string::npos) {
    if (!fs::exists(name)) throw Error("program not found: " + name);
    if (!Executable(name)) throw Error("program is not an executable file: " + name);
    return name;
  }
  const std::vector<std::string> dirs = ProgramSearchPath();
  for (const auto& d : dirs) {
    const fs::path candidate = fs::path(d) / name;
    if (Executable(candidate)) return candidate.string();
  }
  std::string list;
  for (std::size_t i = 1; i < dirs.size(); ++i) list += (i > 1 ? ":" : "") + dirs[i];
  throw Error("program '" + name + "' not found next to kestrel (in " + dirs[0] + ") or on PATH (" +
              (list.empty() ? "PATH is empty" : list) + ")");
}

}  // namespace kestrel
