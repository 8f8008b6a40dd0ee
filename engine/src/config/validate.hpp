// Validation of configuration trees against a ParamSchema, with every
// problem collected (file:line:column, key path, expected vs found) and
// "did you mean" suggestions for unknown keys.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "config/config_node.hpp"
#include "kestrel/params.hpp"

namespace kestrel::config {

/// Validates the mapping `node` (at `key_path`) against `schema`, filling
/// defaults. Keys in `reserved` belong to the caller and are skipped. Every
/// problem goes to `sink`; the returned Params holds what was valid.
Params Validate(const Node& node, const ParamSchema& schema, const std::string& key_path,
                DiagnosticSink& sink, const std::set<std::string>& reserved = {});

/// Reports every key of `node` not in `allowed`, with a suggestion.
void CheckKeys(const Node& node, const std::vector<std::string>& allowed,
               const std::string& key_path, DiagnosticSink& sink);

/// " (did you mean 'x'?)" or "" when no candidate is close.
std::string DidYouMean(const std::string& key, const std::vector<std::string>& candidates);

/// Scalar conversions; false when the text is not of that type.
bool ParseBool(const Node& n, bool* out);
bool ParseInt(const Node& n, std::int64_t* out);
bool ParseDouble(const Node& n, double* out);  ///< finite numbers only

/// A number for messages and docs, with up to six significant digits ("0.1", "1e-05").
std::string ShortNumber(double v);

/// key_path + "." + key (or key alone at the root).
std::string Child(const std::string& key_path, const std::string& key);

}  // namespace kestrel::config
