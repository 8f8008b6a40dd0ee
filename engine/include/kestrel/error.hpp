// One error family for everything a user can get wrong: configuration, data,
// plugins. Every message names where the problem is (file:line:column and the
// key path for configuration, file:line for data, the library file for plugins).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace kestrel {

/// Where a value came from: a file position (1-based line and column), or a
/// pseudo file such as "<command line>" for --set overrides.
struct SourceLocation {
  std::string file;
  int line = 0;    ///< 1-based; 0 when unknown
  int column = 0;  ///< 1-based; 0 when unknown

  /// "file:line:column", "file:line" or "file".
  std::string ToString() const;
  bool Known() const { return !file.empty(); }
};

/// Base of every error Kestrel reports to a user. what() is the full message.
/// (Destructors are defined in the engine library, so every exception's
/// vtable lives there, not in the plugin that threw it.)
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
  ~Error() override;
};

/// One configuration problem: `file:line:column: key.path: message`.
struct Diagnostic {
  SourceLocation where;
  std::string key_path;  ///< e.g. "factors.lidar.sigma"
  std::string message;   ///< what was expected, what was found

  std::string ToString() const;
};

/// A set of configuration problems, reported together.
class ConfigError : public Error {
 public:
  explicit ConfigError(std::vector<Diagnostic> diagnostics);
  ConfigError(const SourceLocation& where, const std::string& key_path,
              const std::string& message);
  ~ConfigError() override;
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

/// Bad input data: names the file (and line or message index) and the field.
class DataError : public Error {
 public:
  using Error::Error;
  ~DataError() override;
};

/// A plugin that cannot be found, loaded or used.
class PluginError : public Error {
 public:
  using Error::Error;
  ~PluginError() override;
};

/// `text` as it may appear inside an error message: bytes below 0x20 (a NUL
/// among them, which would end what()) and 0x7f as \xNN, and at most
/// `max_bytes` of it, with the full size said when cut. For quoting input.
std::string Printable(const std::string& text, std::size_t max_bytes = 80);

/// Collects diagnostics so that all configuration errors are reported at once.
class DiagnosticSink {
 public:
  void Add(const SourceLocation& where, const std::string& key_path,
           const std::string& message) {
    diagnostics_.push_back({where, key_path, message});
  }
  void Add(Diagnostic d) { diagnostics_.push_back(std::move(d)); }
  bool empty() const { return diagnostics_.empty(); }
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
  /// Throws ConfigError with everything collected so far, if anything.
  void ThrowIfAny() const;

 private:
  std::vector<Diagnostic> diagnostics_;
};

}  // namespace kestrel
