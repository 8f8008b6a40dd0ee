// Finding the programs Kestrel starts (scenario simulators, the kestrel
// command itself): one rule for `kestrel simulate` and `kestrel experiment`.
#pragma once

#include <string>
#include <vector>

namespace kestrel {

/// The running executable (absolute).
std::string ExecutablePath();

/// Folders searched for a program given by name, in order: the folder of the
/// running executable (so the build tree and an install tree find their own
/// programs first), then every entry of $PATH.
std::vector<std::string> ProgramSearchPath();

/// A program given by a path (it contains '/') must exist and be executable;
/// a name is looked up in ProgramSearchPath(), the first executable regular
/// file wins. Returns the path; throws kestrel::Error naming every folder
/// searched (or the path) when there is none.
std::string FindProgram(const std::string& name);

}  // namespace kestrel
