// Finding the programs Kestrel starts (scenario simulators, the kestrel
// command itself): one rule for `kestrel simulate` and `kestrel experiment`,
// whether the engine runs in the command or in another program (the Python
// module: the running executable is then python3, not kestrel).
#pragma once

#include <string>
#include <vector>

namespace kestrel {

/// The running executable (absolute).
std::string ExecutablePath();

/// The engine library in use (libkestrel.so), absolute and normalised.
std::string EngineLibraryPath();

/// The folder of this engine's programs: the running executable's folder when
/// it is the kestrel command, else <prefix>/bin of the engine library
/// (<prefix>/lib/libkestrel.so), which is the same folder in the build tree
/// (build/bin, build/lib) and in an install tree.
std::string EngineProgramDir();

/// The kestrel command of this engine (EngineProgramDir()/kestrel; the
/// running executable when it is that command). Throws kestrel::Error when absent.
std::string KestrelCommand();

/// Folders searched for a program given by name, in order: EngineProgramDir()
/// (so the build tree and an install tree find their own programs first),
/// then every entry of $PATH.
std::vector<std::string> ProgramSearchPath();

/// A program given by a path (it contains '/') must exist and be executable;
/// a name is looked up in ProgramSearchPath(), the first executable regular
/// file wins. Returns the path; throws kestrel::Error naming every folder
/// searched (or the path) when there is none.
std::string FindProgram(const std::string& name);

}  // namespace kestrel
