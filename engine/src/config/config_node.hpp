// A YAML document as a tree that remembers, for every value, the file, line
// and column it came from, through `extends:` merges and --set overrides.
// yaml-cpp is used only to parse; it never leaves engine/src/config.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "kestrel/error.hpp"

namespace kestrel::config {

struct Node {
  enum class Kind { kNull, kScalar, kSequence, kMap };
  struct Entry;

  Kind kind = Kind::kNull;
  std::string scalar;   ///< kScalar: the text as written
  bool quoted = false;  ///< kScalar: written in quotes (always a string)
  std::vector<Node> items;     ///< kSequence
  std::vector<Entry> entries;  ///< kMap, in file order
  SourceLocation where;        ///< position of the value

  bool IsMap() const { return kind == Kind::kMap; }
  bool IsScalar() const { return kind == Kind::kScalar; }
  bool IsSequence() const { return kind == Kind::kSequence; }
  bool IsNull() const { return kind == Kind::kNull; }

  const Node* Find(const std::string& key) const;
  Node* Find(const std::string& key);
  const Entry* FindEntry(const std::string& key) const;
  /// Inserts or replaces; returns the stored value.
  Node& Set(const std::string& key, Node value, SourceLocation key_where = {});
  bool Erase(const std::string& key);

  static Node Scalar(std::string text, SourceLocation where, bool quoted = false);
  static Node Map(SourceLocation where);
  /// "mapping", "sequence", "scalar 'abc'", "null"
  std::string Describe() const;
};

struct Node::Entry {
  std::string key;
  SourceLocation key_where;
  Node value;
};

/// Bounds of one YAML file (docs/pipeline.md, section 9): what a pipeline may
/// be, far above what any pipeline is, so that no file can exhaust the machine.
constexpr long kMaxValues = 100000;            ///< values after expanding aliases
constexpr int kMaxDepth = 64;                   ///< nesting of mappings and lists
constexpr std::size_t kMaxFileBytes = 8u << 20;  ///< 8 MiB
constexpr int kMaxExtendsDepth = 16;            ///< files in one chain of extends
constexpr int kMaxExtendsFiles = 64;            ///< files read for one pipeline (a file named twice counts twice)

/// Parses YAML text; `file` names it in locations. Throws ConfigError on
/// syntax errors, on a key given twice in one mapping, and past the bounds.
Node ParseYaml(const std::string& text, const std::string& file);

/// Reads and parses a regular file of at most kMaxFileBytes. Throws
/// ConfigError when it is missing, a directory, a FIFO or device, too large,
/// or cannot be read.
Node LoadYamlFile(const std::string& path);

/// Deep merge: mappings merge key by key (recursively); any other value of
/// `overlay` replaces the one in `base`. A null overlay value removes the key.
void DeepMerge(Node& base, const Node& overlay);

/// Loads a pipeline file, resolving `extends:` (a path or list of paths,
/// relative to the file that names them; merged in order, then the file
/// itself on top). Cycles are errors.
Node LoadWithExtends(const std::string& path);

/// Applies "key.path=value" (value parsed as YAML, so lists and maps work);
/// creates missing mappings; a null value (`~` or `null`) removes the key. Located as "<command line>" with the override text.
void ApplyOverride(Node& root, const std::string& assignment);
/// ApplyOverride for each assignment in order; every error goes to `sink`.
void ApplyOverrides(Node& root, const std::vector<std::string>& assignments, DiagnosticSink& sink);

/// Emits the tree as YAML text (the resolved pipeline).
std::string ToYaml(const Node& node);

/// The value as one line of flow-style YAML (`[1, 2]`, `{a: 1}`, `"quoted"`):
/// the text of a "key.path=value" override that ApplyOverride reads back as
/// the same value.
std::string ToFlowYaml(const Node& node);

/// Directory against which a relative path written at `where` resolves: the
/// directory of that file, or the working directory for the command line.
std::string BaseDirectory(const SourceLocation& where);

/// `path` made absolute against BaseDirectory(where) (unchanged if absolute).
std::string ResolvePath(const std::string& path, const SourceLocation& where);

}  // namespace kestrel::config
