#include "kestrel/error.hpp"

#include <algorithm>

namespace kestrel {
namespace {
std::string Join(const std::vector<Diagnostic>& ds) {
  std::string out;
  for (std::size_t i = 0; i < ds.size(); ++i) {
    if (i) out += '\n';
    out += ds[i].ToString();
  }
  return out;
}
}  // namespace

Error::~Error() = default;
ConfigError::~ConfigError() = default;
DataError::~DataError() = default;
PluginError::~PluginError() = default;

std::string Printable(const std::string& text, std::size_t max_bytes) {
  std::string out;
  const std::size_t n = std::min(text.size(), max_bytes);
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  if (n < text.size()) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

std::string SourceLocation::ToString() const {
  if (file.empty()) return "<unknown>";
  std::string s = file;
  if (line > 0) {
    s += ":" + std::to_string(line);
    if (column > 0) s += ":" + std::to_string(column);
  }
  return s;
}

std::string Diagnostic::ToString() const {
  std::string s = where.ToString() + ": ";
  if (!key_path.empty()) s += key_path + ": ";
  return s + message;
}

ConfigError::ConfigError(std::vector<Diagnostic> diagnostics)
    : Error(Join(diagnostics)), diagnostics_(std::move(diagnostics)) {}

ConfigError::ConfigError(const SourceLocation& where, const std::string& key_path,
                         const std::string& message)
    : ConfigError(std::vector<Diagnostic>{{where, key_path, message}}) {}

void DiagnosticSink::ThrowIfAny() const {
  if (!diagnostics_.empty()) throw ConfigError(diagnostics_);
}

}  // namespace kestrel
