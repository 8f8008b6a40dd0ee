#include "config/validate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace kestrel::config {

std::string ShortNumber(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string Child(const std::string& key_path, const std::string& key) {
  return key_path.empty() ? key : key_path + "." + key;
}

namespace {

std::size_t Levenshtein(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

std::string DidYouMean(const std::string& key, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    std::size_t d = Levenshtein(key, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  std::size_t limit = std::max<std::size_t>(2, key.size() / 3);
  if (best.empty() || best_d > limit) return "";
  return " (did you mean '" + best + "'?)";
}

void CheckKeys(const Node& node, const std::vector<std::string>& allowed,
               const std::string& key_path, DiagnosticSink& sink) {
  for (const auto& e : node.entries) {
    if (std::find(allowed.begin(), allowed.end(), e.key) != allowed.end()) continue;
    std::string list;
    for (std::size_t i = 0; i < allowed.size(); ++i) list += (i ? ", " : "") + allowed[i];
    sink.Add(e.key_where, Child(key_path, e.key),
             "unknown key" + DidYouMean(e.key, allowed) + "; expected one of: " + list);
  }
}

bool ParseBool(const Node& n, bool* out) {
  if (!n.IsScalar() || n.quoted) return false;
  const std::string& s = n.scalar;
  if (s == "true" || s == "True" || s == "TRUE") return *out = true, true;
  if (s == "false" || s == "False" || s == "FALSE") return *out = false, true;
  return false;
}

bool ParseInt(const Node& n, std::int64_t* out) {
  if (!n.IsScalar() || n.quoted || n.scalar.empty()) return false;
  char* end = nullptr;
  errno = 0;
  long long v = std::strtoll(n.scalar.c_str(), &end, 10);
  if (errno != 0 || end != n.scalar.c_str() + n.scalar.size()) return false;
  *out = v;
  return true;
}

bool ParseDouble(const Node& n, double* out) {
  if (!n.IsScalar() || n.quoted || n.scalar.empty()) return false;
  char* end = nullptr;
  double v = std::strtod(n.scalar.c_str(), &end);
  if (end != n.scalar.c_str() + n.scalar.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

namespace {

bool CheckBounds(const ParamSpec& spec, double v, const SourceLocation& where,
                 const std::string& path, DiagnosticSink& sink) {
  if (spec.min && (spec.min_inclusive ? v < *spec.min : v <= *spec.min)) {
    sink.Add(where, path, std::string("expected a number ") + (spec.min_inclusive ? ">= " : "> ") +
                              Num(*spec.min) + ", found " + Num(v));
    return false;
  }
  if (spec.max && (spec.max_inclusive ? v > *spec.max : v >= *spec.max)) {
    sink.Add(where, path, std::string("expected a number ") + (spec.max_inclusive ? "<= " : "< ") +
                              Num(*spec.max) + ", found " + Num(v));
    return false;
  }
  return true;
}

bool ValidateValue(const Node& n, const ParamSpec& spec, const std::string& path,
                   DiagnosticSink& sink, ParamValue* out) {
  out->type = spec.type;
  out->where = n.where;
  const std::string found = "found " + n.Describe();
  switch (spec.type) {
    case ParamType::kBool:
      if (!ParseBool(n, &out->b)) {
        sink.Add(n.where, path, "expected true or false, " + found);
        return false;
      }
      return true;
    case ParamType::kInt:
      if (!ParseInt(n, &out->i)) {
        sink.Add(n.where, path, "expected an integer, " + found);
        return false;
      }
      out->d = static_cast<double>(out->i);
      return CheckBounds(spec, out->d, n.where, path, sink);
    case ParamType::kDouble:
      if (!ParseDouble(n, &out->d)) {
        sink.Add(n.where, path, "expected a finite number" +
                                    (spec.unit.empty() ? "" : " (" + spec.unit + ")") + ", " + found);
        return false;
      }
      return CheckBounds(spec, out->d, n.where, path, sink);
    case ParamType::kString:
    case ParamType::kPath:
      if (!n.IsScalar()) {
        sink.Add(n.where, path, std::string("expected a ") + ParamTypeName(spec.type) + ", " + found);
        return false;
      }
      out->s = spec.type == ParamType::kPath ? ResolvePath(n.scalar, n.where) : n.scalar;
      return true;
    case ParamType::kStringList:
      if (n.IsScalar()) {
        out->list = {n.scalar};
        return true;
      }
      if (!n.IsSequence()) {
        sink.Add(n.where, path, "expected a string or a list of strings, " + found);
        return false;
      }
      for (const auto& i : n.items) {
        if (!i.IsScalar()) {
          sink.Add(i.where, path, "expected a string, found " + i.Describe());
          return false;
        }
        out->list.push_back(i.scalar);
      }
      return true;
    case ParamType::kEnum: {
      if (n.IsScalar() &&
          std::find(spec.choices.begin(), spec.choices.end(), n.scalar) != spec.choices.end()) {
        out->s = n.scalar;
        return true;
      }
      std::string list;
      for (std::size_t i = 0; i < spec.choices.size(); ++i) list += (i ? ", " : "") + spec.choices[i];
      sink.Add(n.where, path,
               "expected one of " + list + ", " + found +
                   (n.IsScalar() ? DidYouMean(n.scalar, spec.choices) : ""));
      return false;
    }
    case ParamType::kVector: {
      std::string want = spec.size > 0 ? std::to_string(spec.size) + " numbers" : "a list of numbers";
      if (spec.broadcast_scalar && spec.size > 0) want += " or one number";
      if (spec.unit.size()) want += " (" + spec.unit + ")";
      double d;
      if (n.IsScalar() && spec.broadcast_scalar && ParseDouble(n, &d)) {
        out->vec.assign(spec.size > 0 ? spec.size : 1, d);
      } else if (n.IsSequence()) {
        for (std::size_t k = 0; k < n.items.size(); ++k) {
          if (!ParseDouble(n.items[k], &d)) {
            sink.Add(n.items[k].where, path + "[" + std::to_string(k) + "]",
                     "expected a finite number, found " + n.items[k].Describe());
            return false;
          }
          out->vec.push_back(d);
        }
        if (spec.size > 0 && static_cast<int>(out->vec.size()) != spec.size) {
          sink.Add(n.where, path, "expected " + want + ", found a list of " +
                                      std::to_string(out->vec.size()));
          return false;
        }
      } else {
        sink.Add(n.where, path, "expected " + want + ", " + found);
        return false;
      }
      for (std::size_t k = 0; k < out->vec.size(); ++k) {
        const bool element = n.IsSequence();
        if (!CheckBounds(spec, out->vec[k], element ? n.items[k].where : n.where,
                         element ? path + "[" + std::to_string(k) + "]" : path, sink))
          return false;  // one report per value
      }
      return true;
    }
    case ParamType::kStruct: {
      if (!n.IsMap()) {
        sink.Add(n.where, path, "expected a mapping, " + found);
        return false;
      }
      std::size_t before = sink.diagnostics().size();
      out->sub = std::make_shared<Params>(Validate(n, *spec.fields, path, sink));
      return sink.diagnostics().size() == before;
    }
    case ParamType::kMap: {
      if (!n.IsMap()) {
        sink.Add(n.where, path, "expected a mapping of names to entries, " + found);
        return false;
      }
      std::size_t before = sink.diagnostics().size();
      for (const auto& e : n.entries) {
        std::string p = Child(path, e.key);
        if (!e.value.IsMap()) {
          sink.Add(e.value.where, p, "expected a mapping, found " + e.value.Describe());
          continue;
        }
        out->map[e.key] = std::make_shared<Params>(Validate(e.value, *spec.fields, p, sink));
      }
      return sink.diagnostics().size() == before;
    }
  }
  return false;
}

}  // namespace

Params Validate(const Node& node, const ParamSchema& schema, const std::string& key_path,
                DiagnosticSink& sink, const std::set<std::string>& reserved) {
  Params params(key_path, node.where);
  std::vector<std::string> allowed = schema.Names();
  allowed.insert(allowed.end(), reserved.begin(), reserved.end());
  if (!node.IsMap() && !node.IsNull()) {
    sink.Add(node.where, key_path, "expected a mapping, found " + node.Describe());
    return params;
  }
  CheckKeys(node, allowed, key_path, sink);
  for (const auto& spec : schema.specs()) {
    std::string path = Child(key_path, spec.name);
    const Node* n = node.Find(spec.name);
    if (!n || n->IsNull()) {
      if (spec.default_value) {
        ParamValue v = *spec.default_value;
        v.where = node.where;
        if (v.type == ParamType::kPath) v.s = ResolvePath(v.s, node.where);
        params.Set(spec.name, v);
      } else if (spec.type == ParamType::kStruct && !spec.optional && !spec.Required()) {
        // A struct whose fields all have defaults may be left out.
        Node empty = Node::Map(node.where);
        ParamValue v;
        if (ValidateValue(empty, spec, path, sink, &v)) params.Set(spec.name, v);
      } else if (spec.type == ParamType::kMap && !spec.optional) {
        ParamValue v;
        v.type = ParamType::kMap;
        v.where = node.where;
        params.Set(spec.name, v);
      } else if (spec.Required()) {
        sink.Add(node.where, path,
                 "required " + spec.TypeString() + " is missing" +
                     (spec.unit.empty() ? "" : " (" + spec.unit + ")") +
                     (spec.doc.empty() ? "" : ": " + spec.doc));
      }
      continue;
    }
    ParamValue v;
    if (ValidateValue(*n, spec, path, sink, &v)) params.Set(spec.name, v);
  }
  return params;
}

}  // namespace kestrel::config
