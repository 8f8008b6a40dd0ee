#include "io/output_stage.hpp"

#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/output_lock.hpp"
#include "kestrel/error.hpp"

namespace kestrel {
namespace fs = std::filesystem;

namespace {

constexpr const char* kStagePrefix = ".kestrel-stage.";
constexpr const char* kJournal = ".kestrel-commit";
constexpr const char* kManifest = ".kestrel-manifest";
constexpr unsigned long long kMinFreeBytes = 4ull << 20;  ///< refuse a folder with less free space

std::vector<std::string> ReadLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) lines.push_back(l);
  return lines;
}

/// "put <name>" / "drop <name>" lines of the journal, and its stage.
struct Journal {
  std::string stage;
  std::vector<std::string> put, drop;
};

Journal ParseJournal(const std::vector<std::string>& lines) {
  Journal j;
  for (const auto& l : lines) {
    if (l.rfind("stage ", 0) == 0) j.stage = l.substr(6);
    else if (l.rfind("put ", 0) == 0) j.put.push_back(l.substr(4));
    else if (l.rfind("drop ", 0) == 0) j.drop.push_back(l.substr(5));
  }
  return j;
}

/// A name from a journal or manifest that stays inside the folder.
bool SafeName(const std::string& name) {
  if (name.empty() || name.front() == '/') return false;
  for (const auto& part : fs::path(name))
    if (part == ".." || part == ".") return false;
  return true;
}

/// Carries out a journal (idempotent: a file already moved is not there to move).
void Apply(const std::string& dir, const Journal& j) {
  std::error_code ec;
  for (const auto& name : j.drop)
    if (SafeName(name)) fs::remove(fs::path(dir) / name, ec);
  for (const auto& name : j.put) {
    if (!SafeName(name) || !SafeName(j.stage)) continue;
    const fs::path from = fs::path(dir) / j.stage / name, to = fs::path(dir) / name;
    if (!fs::exists(from, ec)) continue;
    fs::create_directories(to.parent_path(), ec);
    fs::rename(from, to, ec);
    if (ec) throw Error(to.string() + ": cannot move the run's output into place: " + ec.message());
  }
  std::string manifest;
  for (const auto& name : j.put) manifest += name + "\n";
  WriteFileAtomically((fs::path(dir) / kManifest).string(), manifest);
  if (SafeName(j.stage)) fs::remove_all(fs::path(dir) / j.stage, ec);
  fs::remove(fs::path(dir) / kJournal, ec);
}

}  // namespace

bool RecoverOutputCommit(const std::string& dir) {
  const std::string journal = (fs::path(dir) / kJournal).string();
  if (!fs::exists(journal)) return false;
  Apply(dir, ParseJournal(ReadLines(journal)));
  return true;
}

void CheckOutputLocation(const std::string& dir) {
  EnsureDirectory(dir);
  if (::access(dir.c_str(), W_OK) != 0)
    throw Error(dir + ": the output folder is not writable (" + std::strerror(errno) + "); give another one (-o DIR)");
  struct statvfs vfs {};
  if (::statvfs(dir.c_str(), &vfs) == 0) {
    const unsigned long long free = static_cast<unsigned long long>(vfs.f_bavail) * vfs.f_frsize;
    if (free < kMinFreeBytes)
      throw Error(dir + ": the output location is full (" + std::to_string(free / 1024) +
                  " KiB free; a run needs at least " + std::to_string(kMinFreeBytes >> 20) + " MiB)");
  }
}

OutputStage::OutputStage(const std::string& dir) : dir_(dir) {
  EnsureDirectory(dir);  // CheckOutputLocation() is the caller's, before it takes the lock
  recovered_ = RecoverOutputCommit(dir);
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {  // stages of runs that died before committing
    const std::string name = e.path().filename().string();
    if (name.rfind(kStagePrefix, 0) != 0) continue;
    const long pid = PidAfter(name, kStagePrefix);
    if (pid > 0 && pid != ::getpid() && !ProcessAlive(pid)) fs::remove_all(e.path(), ec);
  }
  stage_ = (fs::path(dir) / (kStagePrefix + std::to_string(::getpid()))).string();
  fs::remove_all(stage_, ec);
  fs::create_directory(stage_, ec);
  if (ec) throw Error(dir + ": cannot write in the output folder: " + ec.message());
}

OutputStage::~OutputStage() {
  if (done_) return;
  std::error_code ec;
  fs::remove_all(stage_, ec);
}

std::vector<std::string> OutputStage::Commit(const std::vector<std::string>& staged,
                                             const std::vector<std::string>& stale) {
  Journal j;
  j.stage = fs::path(stage_).filename().string();
  std::set<std::string> names;
  std::vector<std::string> out;
  for (const auto& s : staged) {
    const std::string rel = fs::path(s).lexically_relative(stage_).string();
    if (!SafeName(rel)) throw Error(s + ": not an output of this run's stage " + stage_);
    if (!names.insert(rel).second) continue;
    j.put.push_back(rel);
    out.push_back((fs::path(dir_) / rel).string());
  }
  std::set<std::string> drop;
  for (const auto& old : ReadLines((fs::path(dir_) / kManifest).string())) drop.insert(old);
  for (const auto& old : stale) drop.insert(old);
  for (const auto& old : drop)
    if (!names.count(old)) j.drop.push_back(old);
  std::string text = "stage " + j.stage + "\n";
  for (const auto& n : j.put) text += "put " + n + "\n";
  for (const auto& n : j.drop) text += "drop " + n + "\n";
  WriteFileAtomically((fs::path(dir_) / kJournal).string(), text);  // from here on the commit happens
  Apply(dir_, j);
  done_ = true;
  return out;
}

void OutputStage::Abandon(const std::string& name, const std::string& as) {
  std::error_code ec;
  fs::rename(fs::path(stage_) / name, fs::path(dir_) / as, ec);
  fs::remove_all(stage_, ec);
  done_ = true;
}

}  // namespace kestrel
