// A scenario file (docs/pipeline.md, "kestrel simulate"): the input of a
// simulator program, with `kestrel_scenario: 1` and `simulator: PROGRAM`;
// every other key belongs to the simulator, which validates it itself
// (kestrel/params_file.hpp).
#pragma once

#include <string>
#include <vector>

#include "config/config_node.hpp"

namespace kestrel {

constexpr int kScenarioFormatVersion = 1;

struct ScenarioFile {
  std::string file;   ///< as given
  config::Node tree;  ///< after extends and the overrides
  std::string simulator;  ///< the `simulator:` value as written
  std::string program;    ///< the program found (a path)
};

/// Loads `file` with its extends chain, applies the overrides
/// ("key.path=value"), checks `kestrel_scenario: 1` and `simulator:`, and
/// finds the program: a name next to the kestrel executable, then on PATH; a
/// path (with '/') relative to the file that sets it. Throws ConfigError with
/// every problem (file:line:column, key path).
ScenarioFile LoadScenarioFile(const std::string& file, const std::vector<std::string>& overrides);

}  // namespace kestrel
