// Shared by the libFuzzer targets (docs/reliability.md): a private folder for
// the files an input becomes, and the rule every target checks.
//
// The rule: whatever the bytes, the code under test returns or throws a
// kestrel::Error (a clear message for the user). Any other exception, a crash,
// a sanitizer report, a hang (-timeout) or a memory blow-up (-rss_limit_mb) is
// a finding. The same targets are built with replay_main.cpp in the regular
// build, where ctest replays the stored corpora (tests/fuzz/corpus/<target>).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

#include "kestrel/error.hpp"
#include "kestrel/params.hpp"

namespace kestrel {
class PluginRegistry;
}

namespace kestrel::fuzz {

/// A folder of this process's own (removed at exit).
const std::string& WorkDir();

/// Writes the bytes to WorkDir()/name and returns the absolute path.
std::string WriteFile(const std::string& name, std::string_view bytes);

/// The input as text, split at its first newline: {first line, the rest}.
std::pair<std::string_view, std::string_view> SplitFirstLine(const std::uint8_t* data, std::size_t size);

/// The bundled plugins (scanned once).
const PluginRegistry& Registry();

/// Validates `section` (YAML text of a data section) against the named data
/// source plugin's schema, creates the source and reads every measurement.
/// Returns the number read. Throws ConfigError / DataError for bad input.
long ReadAllFromSource(const std::string& source_plugin, const std::string& section_yaml);

/// Runs f; a kestrel::Error is an accepted outcome, anything else escapes.
template <class F>
void ExpectOnlyKestrelErrors(F&& f) {
  try {
    f();
  } catch (const kestrel::Error&) {
  }
}

}  // namespace kestrel::fuzz
