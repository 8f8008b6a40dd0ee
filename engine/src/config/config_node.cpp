#include "config/config_node.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <functional>
#include <fstream>
#include <set>
#include <unordered_map>
#include <sstream>

namespace kestrel::config {
namespace fs = std::filesystem;

const Node* Node::Find(const std::string& key) const {
  for (const auto& e : entries)
    if (e.key == key) return &e.value;
  return nullptr;
}
Node* Node::Find(const std::string& key) {
  for (auto& e : entries)
    if (e.key == key) return &e.value;
  return nullptr;
}
const Node::Entry* Node::FindEntry(const std::string& key) const {
  for (const auto& e : entries)
    if (e.key == key) return &e;
  return nullptr;
}
Node& Node::Set(const std::string& key, Node value, SourceLocation key_where) {
  for (auto& e : entries)
    if (e.key == key) {
      e.value = std::move(value);
      if (key_where.Known()) e.key_where = key_where;
      return e.value;
    }
  entries.push_back({key, key_where.Known() ? key_where : value.where, std::move(value)});
  return entries.back().value;
}
bool Node::Erase(const std::string& key) {
  for (auto it = entries.begin(); it != entries.end(); ++it)
    if (it->key == key) {
      entries.erase(it);
      return true;
    }
  return false;
}
Node Node::Scalar(std::string text, SourceLocation where, bool quoted) {
  Node n;
  n.kind = Kind::kScalar;
  n.scalar = std::move(text);
  n.where = std::move(where);
  n.quoted = quoted;
  return n;
}
Node Node::Map(SourceLocation where) {
  Node n;
  n.kind = Kind::kMap;
  n.where = std::move(where);
  return n;
}
std::string Node::Describe() const {
  switch (kind) {
    case Kind::kNull: return "nothing (null)";
    case Kind::kScalar: return "'" + scalar + "'";
    case Kind::kSequence: return "a list of " + std::to_string(items.size());
    case Kind::kMap: return "a mapping";
  }
  return "?";
}

namespace {

SourceLocation Loc(const std::string& file, const YAML::Mark& m) {
  return {file, m.line + 1, m.column + 1};
}

/// What one YAML document may expand to. A pipeline has hundreds of values;
/// nested aliases (`b: [*a, *a, ...]`, each level ten times the one before)
/// expand exponentially, and a file of a few hundred bytes took 52 s and 4 GB
/// before bad_alloc.
struct Budget {
  long values_left = kMaxValues;
};

Node Convert(const YAML::Node& y, const std::string& file, DiagnosticSink& sink,
             const std::string& path, Budget& budget, int depth) {
  Node n;
  n.where = Loc(file, y.Mark());
  if (--budget.values_left < 0)
    throw ConfigError(n.where, path, "more than " + std::to_string(kMaxValues) +
                                         " values in one file (nested YAML aliases?): a pipeline has hundreds");
  if (depth > kMaxDepth)
    throw ConfigError(n.where, path, "nested more than " + std::to_string(kMaxDepth) + " levels deep");
  switch (y.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      n.kind = Node::Kind::kNull;
      break;
    case YAML::NodeType::Scalar:
      n.kind = Node::Kind::kScalar;
      n.scalar = y.Scalar();
      n.quoted = y.Tag() == "!";
      break;
    case YAML::NodeType::Sequence: {
      n.kind = Node::Kind::kSequence;
      int i = 0;
      for (const auto& item : y)
        n.items.push_back(Convert(item, file, sink, path + "[" + std::to_string(i++) + "]", budget, depth + 1));
      break;
    }
    case YAML::NodeType::Map: {
      n.kind = Node::Kind::kMap;
      std::set<std::string> seen;
      for (const auto& kv : y) {
        SourceLocation kw = Loc(file, kv.first.Mark());
        if (!kv.first.IsScalar()) {
          sink.Add(kw, path, "a mapping key must be a plain name");
          continue;
        }
        std::string key = kv.first.Scalar();
        std::string child = path.empty() ? key : path + "." + key;
        if (!seen.insert(key).second) {
          sink.Add(kw, child, "key given twice in the same mapping");
          continue;
        }
        n.entries.push_back({key, kw, Convert(kv.second, file, sink, child, budget, depth + 1)});
      }
      break;
    }
  }
  return n;
}

}  // namespace

Node ParseYaml(const std::string& text, const std::string& file) {
  YAML::Node y;
  try {
    y = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(Loc(file, e.mark), "", "invalid YAML: " + e.msg);
  }
  DiagnosticSink sink;
  Budget budget;
  Node n = Convert(y, file, sink, "", budget, 0);
  sink.ThrowIfAny();
  if (n.IsNull()) {
    n = Node::Map({file, 1, 1});
  }
  return n;
}

Node LoadYamlFile(const std::string& path) {
  // A regular file of bounded size: a FIFO blocked open() forever, /dev/zero
  // grew memory until killed, and a directory read as an empty base.
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (!fs::exists(status)) throw ConfigError(SourceLocation{path}, "", "file not found");
  if (fs::is_directory(status)) throw ConfigError(SourceLocation{path}, "", "is a directory, not a YAML file");
  if (!fs::is_regular_file(status))
    throw ConfigError(SourceLocation{path}, "", "not a regular file (a FIFO, socket or device): not a YAML file");
  const auto size = fs::file_size(path, ec);
  if (!ec && size > kMaxFileBytes)
    throw ConfigError(SourceLocation{path}, "", "larger than " + std::to_string(kMaxFileBytes >> 20) +
                                                    " MiB (" + std::to_string(size) + " bytes): not a pipeline");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(SourceLocation{path}, "", "cannot read the file");
  std::string text(kMaxFileBytes + 1, '\0');  // bounded even if the file grows meanwhile
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxFileBytes)
    throw ConfigError(SourceLocation{path}, "", "larger than " + std::to_string(kMaxFileBytes >> 20) + " MiB: not a pipeline");
  return ParseYaml(text, path);
}

void DeepMerge(Node& base, const Node& overlay) {
  if (!base.IsMap() || !overlay.IsMap()) {
    base = overlay;
    return;
  }
  // Keys looked up through an index, not by a scan per key: merging 4e4 keys
  // took 7.1 s with the scan (quadratic), 1e6 minutes.
  std::unordered_map<std::string, std::size_t> at;
  at.reserve(base.entries.size());
  for (std::size_t i = 0; i < base.entries.size(); ++i) at.emplace(base.entries[i].key, i);
  std::vector<char> erased(base.entries.size(), 0);
  for (const auto& e : overlay.entries) {
    auto it = at.find(e.key);
    if (e.value.IsNull()) {
      if (it != at.end()) erased[it->second] = 1;
      continue;
    }
    if (it == at.end()) {
      at.emplace(e.key, base.entries.size());
      base.entries.push_back({e.key, e.key_where.Known() ? e.key_where : e.value.where, e.value});
      erased.push_back(0);
      continue;
    }
    Node::Entry& existing = base.entries[it->second];
    if (existing.value.IsMap() && e.value.IsMap()) {
      DeepMerge(existing.value, e.value);
    } else {
      existing.value = e.value;
      if (e.key_where.Known()) existing.key_where = e.key_where;
    }
  }
  std::size_t keep = 0;
  for (std::size_t i = 0; i < base.entries.size(); ++i)
    if (!erased[i]) {
      if (keep != i) base.entries[keep] = std::move(base.entries[i]);
      ++keep;
    }
  base.entries.resize(keep);
}

namespace {
Node LoadRecursive(const std::string& path, std::vector<std::string>& stack, int& loads) {
  std::string canonical = fs::weakly_canonical(fs::absolute(path)).string();
  if (static_cast<int>(stack.size()) >= kMaxExtendsDepth)
    throw ConfigError(SourceLocation{path}, "extends",
                      "extends nested more than " + std::to_string(kMaxExtendsDepth) + " files deep (a limit)");
  if (++loads > kMaxExtendsFiles)
    throw ConfigError(SourceLocation{path}, "extends",
                      "extends that read more than " + std::to_string(kMaxExtendsFiles) +
                          " files (counting a file each time it is named; a limit)");
  for (const auto& s : stack)
    if (s == canonical) {
      std::string chain;
      for (const auto& c : stack) chain += c + " -> ";
      throw ConfigError(SourceLocation{path}, "extends", "extends forms a cycle: " + chain + canonical);
    }
  Node doc = LoadYamlFile(path);
  if (!doc.IsMap())
    throw ConfigError(doc.where, "", "a pipeline must be a mapping, found " + doc.Describe());
  const Node::Entry* ext = doc.FindEntry("extends");
  if (!ext) return doc;
  std::vector<const Node*> bases;
  if (ext->value.IsScalar()) {
    bases.push_back(&ext->value);
  } else if (ext->value.IsSequence()) {
    for (const auto& i : ext->value.items) bases.push_back(&i);
  }
  DiagnosticSink sink;
  for (const Node* b : bases)
    if (!b->IsScalar()) sink.Add(b->where, "extends", "expected a file path, found " + b->Describe());
  if (bases.empty()) sink.Add(ext->value.where, "extends", "expected a file path or a list of paths, found " + ext->value.Describe());
  sink.ThrowIfAny();
  stack.push_back(canonical);
  Node merged = Node::Map(doc.where);
  for (const Node* b : bases) {
    std::string base_path = ResolvePath(b->scalar, b->where);
    std::error_code ec;
    const auto status = fs::status(base_path, ec);
    if (!fs::exists(status)) throw ConfigError(b->where, "extends", "file not found: " + base_path);
    if (!fs::is_regular_file(status))
      throw ConfigError(b->where, "extends",
                        (fs::is_directory(status) ? "a directory, not a YAML file: " : "not a regular file (a FIFO or device): ") + base_path);
    Node base = LoadRecursive(base_path, stack, loads);
    DeepMerge(merged, base);
  }
  stack.pop_back();
  Node self = doc;
  self.Erase("extends");
  DeepMerge(merged, self);
  return merged;
}
}  // namespace

Node LoadWithExtends(const std::string& path) {
  std::vector<std::string> stack;
  int loads = 0;
  return LoadRecursive(path, stack, loads);
}

void ApplyOverride(Node& root, const std::string& assignment) {
  SourceLocation where{"<command line: --set " + assignment + ">"};
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(where, "", "expected key.path=value");
  std::string key = assignment.substr(0, eq);
  std::string text = assignment.substr(eq + 1);
  Node value;
  try {
    value = ParseYaml(text.empty() ? "''" : "v: " + text, where.file);
  } catch (const ConfigError&) {
    value = Node::Scalar(text, where, true);
  }
  // Take the "v" entry out before assigning: assigning a Node from a part of
  // itself would read the entry after the assignment has freed it.
  if (Node* v = value.Find("v")) {
    Node inner = std::move(*v);
    value = std::move(inner);
  }
  // Re-stamp every location of the value with the command line.
  std::function<void(Node&)> stamp = [&](Node& n) {
    n.where = where;
    for (auto& i : n.items) stamp(i);
    for (auto& e : n.entries) {
      e.key_where = where;
      stamp(e.value);
    }
  };
  stamp(value);
  Node* cur = &root;
  std::size_t start = 0;
  while (true) {
    auto dot = key.find('.', start);
    std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty()) throw ConfigError(where, key, "empty key in the key path");
    if (!cur->IsMap()) *cur = Node::Map(where);
    if (dot == std::string::npos) {
      if (value.IsNull()) cur->Erase(part);  // as in extends: null removes the key
      else cur->Set(part, value, where);
      return;
    }
    Node* next = cur->Find(part);
    if (!next) next = &cur->Set(part, Node::Map(where), where);
    cur = next;
    start = dot + 1;
  }
}

void ApplyOverrides(Node& root, const std::vector<std::string>& assignments, DiagnosticSink& sink) {
  for (const auto& a : assignments) {
    try {
      ApplyOverride(root, a);
    } catch (const ConfigError& e) {
      for (const auto& d : e.diagnostics()) sink.Add(d);
    }
  }
}

namespace {
void Emit(YAML::Emitter& out, const Node& n, bool flow = false) {
  switch (n.kind) {
    case Node::Kind::kNull: out << YAML::Null; break;
    case Node::Kind::kScalar:
      if (n.quoted) out << YAML::DoubleQuoted << n.scalar;
      else out << n.scalar;
      break;
    case Node::Kind::kSequence: {
      bool flat = true;
      for (const auto& i : n.items) flat = flat && i.IsScalar();
      if (flat || flow) out << YAML::Flow;
      out << YAML::BeginSeq;
      for (const auto& i : n.items) Emit(out, i, flow);
      out << YAML::EndSeq;
      break;
    }
    case Node::Kind::kMap:
      if (flow) out << YAML::Flow;
      out << YAML::BeginMap;
      for (const auto& e : n.entries) {
        out << YAML::Key << e.key << YAML::Value;
        Emit(out, e.value, flow);
      }
      out << YAML::EndMap;
      break;
  }
}
}  // namespace

std::string ToYaml(const Node& node) {
  YAML::Emitter out;
  Emit(out, node);
  return std::string(out.c_str()) + "\n";
}

std::string ToFlowYaml(const Node& node) {
  if (node.IsNull()) return "~";
  YAML::Emitter out;
  Emit(out, node, true);
  return out.c_str();
}

std::string BaseDirectory(const SourceLocation& where) {
  if (where.file.empty() || where.file[0] == '<') return fs::current_path().string();
  return fs::absolute(where.file).parent_path().string();
}

std::string ResolvePath(const std::string& path, const SourceLocation& where) {
  if (path.empty()) return path;
  fs::path p(path);
  if (p.is_absolute()) return p.lexically_normal().string();
  return (fs::path(BaseDirectory(where)) / p).lexically_normal().string();
}

}  // namespace kestrel::config
