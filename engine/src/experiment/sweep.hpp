// Parameter sweeps in an experiment file (docs/experiments.md, "Sweeps"): a
// grid over pipeline keys and scenario keys (`scenario.<key>`), each axis a
// list, a linear range or a log range, expanded into ordinary variants with
// readable names (`<sweep>-<key>=<value>-...`).
#pragma once

#include <string>
#include <vector>

#include "config/config_node.hpp"
#include "kestrel/error.hpp"

namespace kestrel {

/// Bounds on what a sweep may expand to (docs/experiments.md), far above any
/// study, so that a typo cannot ask for a billion runs.
constexpr int kMaxSweepValues = 1000;     ///< values on one axis
constexpr int kMaxVariants = 10000;       ///< variants in one experiment, hand-written and swept
constexpr std::size_t kMaxVariantName = 200;  ///< characters (a folder name; NAME_MAX is 255)

/// One axis of a sweep: a dotted key (a pipeline key, or `scenario.<key>` for
/// the scenario file) and its values, each as YAML text.
struct SweepAxis {
  std::string key;                 ///< as written
  std::string label;               ///< the shortest unique tail of the key among the sweep's axes (names, figures)
  bool scenario = false;           ///< key starts with "scenario."
  bool log = false;                ///< a log range (figures use a log axis)
  bool numeric = false;            ///< every value is a number
  std::vector<config::Node> values;
};

struct Sweep {
  std::string name;
  std::string description;
  std::string base;                ///< a hand-written variant whose overrides come first, or ""
  config::Node set;                ///< fixed overrides of every grid point (a mapping, or null)
  std::vector<SweepAxis> axes;     ///< the grid, first axis outermost
};

/// One grid point of a sweep, as the runner and the figures need it.
struct SweepPoint {
  std::string variant;                     ///< its variant name
  std::vector<std::string> values;         ///< one text per axis
};

/// Parses `sweep:` (a mapping of sweep names to {description, base, set,
/// grid}). Problems go to `sink` with their file, line and key.
std::vector<Sweep> ParseSweeps(const config::Node& sweeps, DiagnosticSink& sink);

/// The variant name of one grid point: "<sweep>-<label>=<value>-..." (a
/// value that is not a scalar is named by its index, "#k").
std::string SweepVariantName(const Sweep& sweep, const std::vector<std::size_t>& index);

/// Every grid point's index vector, first axis outermost.
std::vector<std::vector<std::size_t>> SweepGrid(const Sweep& sweep);

/// Text of a value for names and sweeps.json ('/', ',', '"' and line breaks
/// replaced, so that a name is a folder name and a CSV field).
std::string SweepValueText(const config::Node& value);

}  // namespace kestrel
