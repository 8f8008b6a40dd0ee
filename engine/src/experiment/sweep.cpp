#include "experiment/sweep.hpp"

#include <cmath>
#include <cstdio>

#include "config/validate.hpp"

namespace kestrel {
using config::Node;

namespace {

// Six significant digits: the value a run receives is the value its name shows.
std::string RangeText(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::vector<std::string> Split(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

std::string Tail(const std::vector<std::string>& parts, std::size_t n) {
  std::string s;
  for (std::size_t i = parts.size() - n; i < parts.size(); ++i) s += (s.empty() ? "" : ".") + parts[i];
  return s;
}

// The values of one axis: [a, b, ...], {from, to, step}, or {from, to, count[, log]}.
void ParseAxis(const Node& spec, const std::string& path, SweepAxis* axis, DiagnosticSink& sink) {
  if (spec.IsSequence()) {
    if (spec.items.empty()) sink.Add(spec.where, path, "expected at least one value");
    if (static_cast<int>(spec.items.size()) > kMaxSweepValues)
      sink.Add(spec.where, path, "at most " + std::to_string(kMaxSweepValues) + " values on one axis");
    axis->values = spec.items;
    axis->numeric = !spec.items.empty();
    for (std::size_t i = 0; i < spec.items.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (SweepValueText(spec.items[i]) == SweepValueText(spec.items[j]) && spec.items[i].IsScalar() &&
            spec.items[j].IsScalar())
          sink.Add(spec.items[i].where, path, "the value " + spec.items[i].Describe() + " is given twice");
    for (const Node& v : spec.items) {
      double d = 0;
      if (!v.IsScalar() || v.quoted || !config::ParseDouble(v, &d)) axis->numeric = false;
    }
    return;
  }
  if (!spec.IsMap()) {
    sink.Add(spec.where, path, "expected a list of values, {from, to, step} or {from, to, count, log}, found " + spec.Describe());
    return;
  }
  config::CheckKeys(spec, {"from", "to", "step", "count", "log"}, path, sink);
  double from = 0, to = 0;
  const Node* f = spec.Find("from");
  const Node* t = spec.Find("to");
  bool ok = true;
  if (!f || !config::ParseDouble(*f, &from)) {
    sink.Add(f ? f->where : spec.where, path + ".from", "expected the first value (a number)");
    ok = false;
  }
  if (!t || !config::ParseDouble(*t, &to)) {
    sink.Add(t ? t->where : spec.where, path + ".to", "expected the last value (a number)");
    ok = false;
  }
  if (const Node* l = spec.Find("log"); l && !config::ParseBool(*l, &axis->log))
    sink.Add(l->where, path + ".log", "expected true or false, found " + l->Describe());
  const Node* step = spec.Find("step");
  const Node* count = spec.Find("count");
  if ((step != nullptr) == (count != nullptr)) {
    sink.Add(spec.where, path, "give either step (a linear range) or count (linear, or with log: true logarithmic)");
    return;
  }
  if (step && axis->log) {
    sink.Add(step->where, path + ".step", "a log range takes count, not step");
    return;
  }
  if (!ok) return;
  std::vector<double> values;
  if (step) {
    double s = 0;
    if (!config::ParseDouble(*step, &s) || s <= 0) {
      sink.Add(step->where, path + ".step", "expected a positive number, found " + step->Describe());
      return;
    }
    if (to < from) {
      sink.Add(t->where, path + ".to", "expected to >= from with a step");
      return;
    }
    const double n = std::floor((to - from) / s * (1 + 1e-12) + 1e-9);
    if (n + 1 > kMaxSweepValues) {
      sink.Add(step->where, path + ".step", "gives " + RangeText(n + 1) + " values; at most " +
                                                std::to_string(kMaxSweepValues) + " on one axis");
      return;
    }
    for (int k = 0; k <= static_cast<int>(n); ++k) {
      const double v = from + k * s;
      values.push_back(std::fabs(v) < 1e-9 * s ? 0.0 : v);  // -0.3 + 3 * 0.1 is 0, not 5.55e-17
    }
  } else {
    std::int64_t n = 0;
    if (!config::ParseInt(*count, &n) || n < 1 || n > kMaxSweepValues) {
      sink.Add(count->where, path + ".count", "expected a number of values from 1 to " + std::to_string(kMaxSweepValues) +
                                                  ", found " + count->Describe());
      return;
    }
    if (axis->log && (from <= 0 || to <= 0)) {
      sink.Add(spec.where, path, "a log range needs from > 0 and to > 0");
      return;
    }
    for (std::int64_t k = 0; k < n; ++k) {
      const double u = n == 1 ? 0.0 : static_cast<double>(k) / static_cast<double>(n - 1);
      values.push_back(axis->log ? std::exp(std::log(from) + u * (std::log(to) - std::log(from))) : from + u * (to - from));
    }
  }
  for (double v : values) {
    const std::string text = RangeText(v);
    for (const Node& before : axis->values)
      if (before.scalar == text) {
        sink.Add(spec.where, path, "gives the value " + text + " twice (values are rounded to six significant digits)");
        return;
      }
    axis->values.push_back(Node::Scalar(text, spec.where));
  }
  axis->numeric = true;
}

}  // namespace

std::string SweepValueText(const Node& value) {
  if (value.IsScalar()) {
    std::string s = value.scalar;
    for (char& c : s)
      if (c == '/' || c == '\n' || c == '\0' || c == '"') c = '_';
      else if (c == ',') c = ';';
    return s;
  }
  return config::ToFlowYaml(value);
}

std::vector<Sweep> ParseSweeps(const Node& node, DiagnosticSink& sink) {
  std::vector<Sweep> sweeps;
  if (!node.IsMap()) {
    sink.Add(node.where, "sweep", "expected a mapping of sweep names to {grid: {key.path: values}}, found " + node.Describe());
    return sweeps;
  }
  for (const auto& entry : node.entries) {
    const std::string path = "sweep." + entry.key;
    Sweep s;
    s.name = entry.key;
    if (entry.key.empty() || entry.key.find('/') != std::string::npos)
      sink.Add(entry.key_where, path, "a sweep name must be usable in folder names");
    if (!entry.value.IsMap()) {
      sink.Add(entry.value.where, path, "expected {grid: {key.path: values}, set: {...}, base: VARIANT}, found " +
                                            entry.value.Describe());
      continue;
    }
    config::CheckKeys(entry.value, {"description", "base", "set", "grid"}, path, sink);
    if (const Node* d = entry.value.Find("description"); d && d->IsScalar()) s.description = d->scalar;
    if (const Node* b = entry.value.Find("base")) {
      if (!b->IsScalar()) sink.Add(b->where, path + ".base", "expected a variant name, found " + b->Describe());
      else s.base = b->scalar;
    }
    if (const Node* st = entry.value.Find("set")) {
      if (!st->IsMap()) sink.Add(st->where, path + ".set", "expected a mapping of key.path: value, found " + st->Describe());
      else s.set = *st;
    }
    const Node* grid = entry.value.Find("grid");
    if (!grid || !grid->IsMap() || grid->entries.empty()) {
      sink.Add(grid ? grid->where : entry.value.where, path + ".grid",
               "expected a mapping of key.path to values: [a, b], {from, to, step} or {from, to, count, log}");
      continue;
    }
    for (const auto& axis_entry : grid->entries) {
      SweepAxis axis;
      axis.key = axis_entry.key;
      axis.scenario = axis.key.rfind("scenario.", 0) == 0;
      if (axis.key.empty() || axis.key.front() == '.' || axis.key.back() == '.' ||
          axis.key.find("..") != std::string::npos || axis.key == "scenario.")
        sink.Add(axis_entry.key_where, path + ".grid." + axis.key, "expected a dotted key path (e.g. factors.hover.sigma)");
      ParseAxis(axis_entry.value, path + ".grid." + axis.key, &axis, sink);
      s.axes.push_back(std::move(axis));
    }
    // Labels: the shortest tail of each key that no other axis shares.
    for (auto& a : s.axes) {
      const auto parts = Split(a.key);
      for (std::size_t n = 1; n <= parts.size(); ++n) {
        a.label = Tail(parts, n);
        bool unique = true;
        for (const auto& other : s.axes) {
          if (&other == &a) continue;
          const auto op = Split(other.key);
          if (op.size() >= n && Tail(op, n) == a.label) unique = false;
        }
        if (unique) break;
      }
    }
    sweeps.push_back(std::move(s));
  }
  return sweeps;
}

std::vector<std::vector<std::size_t>> SweepGrid(const Sweep& sweep) {
  std::vector<std::vector<std::size_t>> grid;
  for (const auto& a : sweep.axes)
    if (a.values.empty()) return grid;
  std::vector<std::size_t> index(sweep.axes.size(), 0);
  while (true) {
    grid.push_back(index);
    if (static_cast<int>(grid.size()) > kMaxVariants) return grid;  // the caller reports the bound
    int k = static_cast<int>(index.size()) - 1;  // the last axis varies fastest
    while (k >= 0 && ++index[k] == sweep.axes[k].values.size()) index[k--] = 0;
    if (k < 0) return grid;
  }
}

std::string SweepVariantName(const Sweep& sweep, const std::vector<std::size_t>& index) {
  std::string name = sweep.name;
  for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
    const Node& v = sweep.axes[a].values[index[a]];
    name += "-" + sweep.axes[a].label + "=" + (v.IsScalar() ? SweepValueText(v) : "#" + std::to_string(index[a]));
  }
  return name;
}

}  // namespace kestrel
