// Writes a whole file or nothing: the text goes to a temporary file beside the
// target, which is renamed over it only when complete. A failed run never
// leaves a half-written output, and never removes what is already there.
#pragma once

#include <string>

namespace kestrel {

/// Throws kestrel::Error naming the path when it cannot write.
void WriteFileAtomically(const std::string& path, const std::string& contents);

/// Creates the folder (and parents); throws kestrel::Error naming it on failure.
void EnsureDirectory(const std::string& dir);

}  // namespace kestrel
