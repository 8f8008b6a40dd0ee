// Parameters from a YAML file of your own, checked like a pipeline: for
// programs around the engine (a scenario simulator, a tool) that want
// Kestrel's `extends:`, `--set key.path=value` and error reporting for their
// own configuration.
//
// Example (a simulator's main; see docs/pipeline.md, "kestrel simulate"):
//
//   ParamSchema s;
//   s.Int("seed", "", "random seed").Default(1);
//   s.Double("duration", "s", "length of the scenario").Default(150).Min(0, false);
//   ParamSchema lidar;
//   lidar.Double("rate_hz", "Hz", "detection rate").Default(10).Min(0, false);
//   s.Struct("lidar", lidar, "LiDAR detections");
//
//   std::vector<std::string> sets = ...;  // every --set, in order
//   if (seed_given) sets.push_back("seed=" + std::to_string(seed));
//   Params p = LoadParamsFile(scenario_file, s, sets, {"kestrel_scenario", "simulator"});
//   double rate = p.Struct("lidar").Double("rate_hz");
//
// On any mistake LoadParamsFile throws a ConfigError listing every problem,
// one per line, as `file:line:column: key.path: message` (with "did you mean"
// for a misspelt key); print e.what() and exit non-zero.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "kestrel/params.hpp"

namespace kestrel {

/// Loads `path` (a YAML mapping; `extends:` a file or a list of files, each
/// relative to the file naming it, deep-merged in order under the file
/// itself), applies each override ("key.path=value", the value read as YAML;
/// a null value removes the key), then validates the whole tree against
/// `schema`, filling defaults. Top-level keys in `reserved` are accepted and
/// skipped (e.g. "kestrel_scenario", "simulator"). `path == ""` means no file:
/// defaults and overrides only.
///
/// Throws ConfigError with every problem found (an unreadable file or a
/// YAML syntax error stops at that error; bad overrides, unknown keys, wrong
/// types and out-of-range values are all collected).
Params LoadParamsFile(const std::string& path, const ParamSchema& schema,
                      const std::vector<std::string>& overrides = {},
                      const std::set<std::string>& reserved = {});

/// The Markdown reference table of a schema, as in docs/plugins/*.md:
/// a header row (key, type, unit, default, range, meaning) and one row per
/// parameter; fields of structs and maps follow as `a.b` and `a.<name>.b`.
std::string ParamsMarkdown(const ParamSchema& schema);

}  // namespace kestrel
