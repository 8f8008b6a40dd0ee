#include "experiment/experiment_config.hpp"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <optional>
#include <regex>
#include <set>

#include "config/validate.hpp"
#include "experiment/scenario_file.hpp"

namespace kestrel {
using config::Node;

void SetAtPath(Node& root, const std::string& key_path, const Node& value) {
  Node* cur = &root;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key_path.find('.', start);
    const std::string part = key_path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!cur->IsMap()) *cur = Node::Map(value.where);
    if (dot == std::string::npos) {
      cur->Set(part, value, value.where);
      return;
    }
    Node* next = cur->Find(part);
    if (!next || !next->IsMap()) next = &cur->Set(part, Node::Map(value.where), value.where);
    cur = next;
    start = dot + 1;
  }
}

namespace {

// A `set:` mapping of a variant or a sweep: `scenario.<key>` entries go to the
// scenario (as --set key=value), every other key over the base pipeline.
void ApplySet(const Node& set, ExperimentVariant* v) {
  for (const auto& kv : set.entries) {
    if (kv.key.rfind("scenario.", 0) == 0) v->scenario_sets.push_back(kv.key.substr(9) + "=" + config::ToFlowYaml(kv.value));
    else SetAtPath(v->overrides, kv.key, kv.value);
  }
}

// OUT/data/<tag>/ for a variant's own scenario overrides: readable when short.
std::string DataTag(const std::vector<std::string>& sets) {
  if (sets.empty()) return "";
  std::string tag;
  for (const auto& s : sets) tag += (tag.empty() ? "" : ",") + s;
  for (char& c : tag)
    if (c == '/' || c == ' ' || c == '\n' || c == '\0' || c == '"' || c == '\'') c = '_';
  std::string raw;
  for (const auto& s : sets) raw += (raw.empty() ? "" : ",") + s;
  // Readable when the text is safe as it is; otherwise (a character replaced,
  // or too long) a hash of the exact text keeps different sets apart.
  if (tag != raw || tag.size() > 120) {
    char h[20];
    std::snprintf(h, sizeof h, "%016zx", std::hash<std::string>{}(raw));
    tag = tag.substr(0, 100) + "~" + h;
  }
  return tag;
}

void ParseSlurm(const Node& n, SlurmSettings* s, DiagnosticSink& sink) {
  if (!n.IsMap()) {
    sink.Add(n.where, "slurm", "expected {partition, time, mem, cpus, max_parallel, runs_per_task, account, extra}, found " + n.Describe());
    return;
  }
  config::CheckKeys(n, {"partition", "time", "mem", "cpus", "max_parallel", "runs_per_task", "account", "extra"}, "slurm",
                    sink);
  auto text = [&](const char* key, std::string* out, const std::regex& form, const char* expected) {
    const Node* v = n.Find(key);
    if (!v) return;
    if (!v->IsScalar() || !std::regex_match(v->scalar, form))
      sink.Add(v->where, std::string("slurm.") + key, std::string("expected ") + expected + ", found " + v->Describe());
    else *out = v->scalar;
  };
  text("partition", &s->partition, std::regex("[A-Za-z0-9_.,-]+"), "a partition name");
  text("account", &s->account, std::regex("[A-Za-z0-9_.-]+"), "an account name");
  text("time", &s->time, std::regex("([0-9]+-)?[0-9]+(:[0-9]{2}){0,2}"), "a time limit as minutes, HH:MM:SS or D-HH:MM:SS");
  text("mem", &s->mem, std::regex("[0-9]+[KMGT]?"), "memory per task, e.g. 2G or 512M");
  auto count = [&](const char* key, int* out, int lo, int hi) {
    const Node* v = n.Find(key);
    std::int64_t x = 0;
    if (!v) return;
    if (!config::ParseInt(*v, &x) || x < lo || x > hi)
      sink.Add(v->where, std::string("slurm.") + key,
               "expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", found " + v->Describe());
    else *out = static_cast<int>(x);
  };
  count("cpus", &s->cpus, 1, 1024);
  count("max_parallel", &s->max_parallel, 1, 100000);
  count("runs_per_task", &s->runs_per_task, 1, 1000);
  if (const Node* x = n.Find("extra")) {
    if (!x->IsSequence()) sink.Add(x->where, "slurm.extra", "expected a list of sbatch arguments, found " + x->Describe());
    else
      for (const auto& i : x->items) {
        if (!i.IsScalar() || i.scalar.rfind("--", 0) != 0 || i.scalar.find('\n') != std::string::npos)
          sink.Add(i.where, "slurm.extra", "expected an sbatch option such as --qos=short, found " + i.Describe());
        else s->extra.push_back(i.scalar);
      }
  }
}

}  // namespace

ExperimentConfig LoadExperiment(const std::string& file) {
  if (!std::filesystem::exists(file)) throw ConfigError(SourceLocation{file}, "", "experiment file not found");
  const Node doc = config::LoadYamlFile(file);
  DiagnosticSink sink;
  ExperimentConfig e;
  e.file = file;
  config::CheckKeys(doc, {"kestrel_experiment", "name", "description", "pipeline", "dataset", "scenario", "seeds",
                          "data_key", "data_file", "variants", "sweep", "compare", "metrics", "figures", "backend",
                          "slurm"},
                    "", sink);
  std::int64_t version = 0;
  const Node* v = doc.Find("kestrel_experiment");
  if (!v || !config::ParseInt(*v, &version) || version != 1)
    sink.Add(v ? v->where : doc.where, "kestrel_experiment", "expected the experiment DSL version: kestrel_experiment: 1");
  auto scalar = [&](const char* key, bool required) -> const Node* {
    const Node* n = doc.Find(key);
    if (!n && required) sink.Add(doc.where, key, "missing");
    if (n && !n->IsScalar()) {
      sink.Add(n->where, key, "expected a single value, found " + n->Describe());
      return nullptr;
    }
    return n;
  };
  if (const Node* n = scalar("name", true)) e.name = n->scalar;
  if (const Node* n = scalar("pipeline", true)) {
    e.pipeline = config::ResolvePath(n->scalar, n->where);
    if (!std::filesystem::exists(e.pipeline)) sink.Add(n->where, "pipeline", "file not found: " + e.pipeline);
  }
  if (const Node* n = scalar("data_key", false)) e.data_key = n->scalar;
  if (const Node* n = scalar("data_file", false)) {
    e.data_file = n->scalar;
    if (e.data_file.empty() || e.data_file.find('/') != std::string::npos || e.data_file == "." || e.data_file == "..")
      sink.Add(n->where, "data_file", "expected a file name inside the data folder (e.g. uav_ugv.bag), found '" +
                                          e.data_file + "'");
  }
  const Node* ds = doc.Find("dataset");
  const Node* sc = doc.Find("scenario");
  if ((ds != nullptr) == (sc != nullptr))
    sink.Add(doc.where, "dataset",
             "give either dataset: {dir: <folder>} or, with seeds, scenario: {file: SCENARIO.yaml} (or {program: ..., args: [...]})");
  if (ds) {
    config::CheckKeys(*ds, {"dir"}, "dataset", sink);
    const Node* d = ds->Find("dir");
    if (!d || !d->IsScalar()) sink.Add(ds->where, "dataset.dir", "expected the data folder");
    else e.dataset_dir = config::ResolvePath(d->scalar, d->where);
    e.seeds = {0};
  }
  if (sc && !sc->IsMap()) {
    sink.Add(sc->where, "scenario", "expected {file: SCENARIO.yaml, set: {...}} or {program: ..., args: [...]}, found " + sc->Describe());
  } else if (sc) {
    config::CheckKeys(*sc, {"file", "set", "program", "args"}, "scenario", sink);
    const Node* f = sc->Find("file");
    const Node* p = sc->Find("program");
    if (f) {
      for (const char* k : {"program", "args"})
        if (const Node::Entry* other = sc->FindEntry(k))
          sink.Add(other->key_where, std::string("scenario.") + k,
                   "scenario.file runs the file's simulator: give either file (and set) or program (and args)");
      if (!f->IsScalar() || f->scalar.empty()) {
        sink.Add(f->where, "scenario.file", "expected the scenario file, found " + f->Describe());
      } else {
        e.scenario_file = config::ResolvePath(f->scalar, f->where);
        if (!std::filesystem::is_regular_file(e.scenario_file))
          sink.Add(f->where, "scenario.file", "file not found: " + e.scenario_file);
      }
      if (const Node* set = sc->Find("set")) {
        if (!set->IsMap()) sink.Add(set->where, "scenario.set", "expected a mapping of key.path: value, found " + set->Describe());
        else
          for (const auto& kv : set->entries) e.scenario_sets.push_back(kv.key + "=" + config::ToFlowYaml(kv.value));
      }
      // The scenario's own checks (kestrel_scenario, simulator, the program), now rather than per seed.
      if (!e.scenario_file.empty() && std::filesystem::is_regular_file(e.scenario_file)) {
        try {
          LoadScenarioFile(e.scenario_file, e.scenario_sets);
        } catch (const ConfigError& err) {
          for (const auto& d : err.diagnostics()) sink.Add(d);
        }
      }
    } else {
      if (const Node::Entry* set = sc->FindEntry("set"))
        sink.Add(set->key_where, "scenario.set", "set applies to a scenario file: give scenario.file");
      e.simulator = p && p->IsScalar() ? p->scalar : "kestrel-uav-ugv-sim";
      if (e.simulator.find('/') != std::string::npos && p) e.simulator = config::ResolvePath(e.simulator, p->where);
      if (const Node* a = sc->Find("args")) {
        if (!a->IsSequence()) sink.Add(a->where, "scenario.args", "expected a list of arguments, found " + a->Describe());
        else
          for (const auto& i : a->items) {
            if (!i.IsScalar()) sink.Add(i.where, "scenario.args", "expected text, found " + i.Describe());
            else e.simulator_args.push_back(i.scalar);
          }
      }
    }
    const Node* s = doc.Find("seeds");
    std::int64_t n = 0;
    if (!s) {
      sink.Add(doc.where, "seeds", "a simulated scenario needs seeds: a list, or {count: N, first: K}");
    } else if (s->IsSequence()) {
      for (const auto& i : s->items) {
        if (!config::ParseInt(i, &n)) sink.Add(i.where, "seeds", "expected an integer seed, found " + i.Describe());
        else e.seeds.push_back(n);
      }
    } else if (s->IsMap()) {
      config::CheckKeys(*s, {"count", "first"}, "seeds", sink);
      std::int64_t count = 0, first = 1;
      if (!s->Find("count") || !config::ParseInt(*s->Find("count"), &count) || count < 1)
        sink.Add(s->where, "seeds.count", "expected a positive number of seeds");
      if (s->Find("first") && !config::ParseInt(*s->Find("first"), &first))
        sink.Add(s->Find("first")->where, "seeds.first", "expected an integer");
      for (std::int64_t k = 0; k < count; ++k) e.seeds.push_back(first + k);
    } else {
      sink.Add(s->where, "seeds", "expected a list of seeds or {count, first}, found " + s->Describe());
    }
    if (e.seeds.empty() && s) sink.Add(s->where, "seeds", "expected at least one seed");
  }
  const Node* vars = doc.Find("variants");
  if (!vars || !vars->IsMap() || vars->entries.empty()) {
    sink.Add(vars ? vars->where : doc.where, "variants", "expected a mapping of variant names to {set: {key.path: value}}");
  } else {
    for (const auto& entry : vars->entries) {
      const std::string path = "variants." + entry.key;
      ExperimentVariant var;
      var.name = entry.key;
      var.overrides = Node::Map(entry.value.where);
      if (entry.key.empty() || entry.key.find_first_of("/,\"\n") != std::string::npos || entry.key == "." ||
          entry.key == ".." || entry.key.size() > kMaxVariantName)
        sink.Add(entry.key_where, path,
                 "a variant name must be usable as a folder name and a CSV field: no '/', ',' or '\"', at most " +
                     std::to_string(kMaxVariantName) + " characters");
      if (entry.value.IsNull()) {  // the base pipeline as it is
      } else if (!entry.value.IsMap()) {
        sink.Add(entry.value.where, path, "expected {set: {...}, description: ...}, found " + entry.value.Describe());
      } else {
        config::CheckKeys(entry.value, {"set", "description"}, path, sink);
        if (const Node* d = entry.value.Find("description"); d && d->IsScalar()) var.description = d->scalar;
        if (const Node* set = entry.value.Find("set")) {
          if (!set->IsMap()) sink.Add(set->where, path + ".set", "expected a mapping of key.path: value");
          else ApplySet(*set, &var);
        }
      }
      e.variants.push_back(std::move(var));
    }
  }
  const std::size_t hand_written = e.variants.size();
  if (static_cast<int>(hand_written) > kMaxVariants)
    sink.Add(vars->where, "variants", "more than " + std::to_string(kMaxVariants) + " variants");
  if (const Node* sw = doc.Find("sweep")) {
    e.sweeps = ParseSweeps(*sw, sink);
    for (const Sweep& s : e.sweeps) {
      // A copy: the variants grow below.
      std::optional<ExperimentVariant> base;
      if (!s.base.empty()) {
        for (std::size_t i = 0; i < hand_written; ++i)
          if (e.variants[i].name == s.base) base = e.variants[i];
        if (!base) {
          std::vector<std::string> names;
          for (std::size_t i = 0; i < hand_written; ++i) names.push_back(e.variants[i].name);
          sink.Add(sw->Find(s.name)->Find("base")->where, "sweep." + s.name + ".base",
                   "no variant '" + s.base + "' among the variants" + config::DidYouMean(s.base, names));
        }
      }
      const auto grid = SweepGrid(s);
      if (static_cast<int>(e.variants.size() + grid.size()) > kMaxVariants) {
        sink.Add(sw->Find(s.name)->where, "sweep." + s.name,
                 "expands to more than " + std::to_string(kMaxVariants) + " variants in all");
        break;
      }
      for (const auto& index : grid) {
        if (SweepVariantName(s, index).size() > kMaxVariantName) {
          sink.Add(sw->Find(s.name)->where, "sweep." + s.name,
                   "gives the variant name '" + SweepVariantName(s, index).substr(0, 60) + "...', longer than " +
                       std::to_string(kMaxVariantName) + " characters: use a shorter sweep name or values");
          break;
        }
        ExperimentVariant v;
        if (base) v = *base;
        else v.overrides = Node::Map(sw->where);
        v.name = SweepVariantName(s, index);
        v.description = s.description.empty() ? v.name : s.description;
        v.sweep = s.name;
        if (s.set.IsMap()) ApplySet(s.set, &v);
        Node point = Node::Map(sw->where);
        for (std::size_t a = 0; a < s.axes.size(); ++a) {
          point.Set(s.axes[a].key, s.axes[a].values[index[a]]);
          v.sweep_values.push_back(SweepValueText(s.axes[a].values[index[a]]));
        }
        ApplySet(point, &v);
        e.variants.push_back(std::move(v));
      }
    }
  }
  {
    std::set<std::string> seen;
    for (const auto& v : e.variants)
      if (!seen.insert(v.name).second)
        sink.Add(doc.Find("sweep") ? doc.Find("sweep")->where : doc.where, "sweep",
                 "variant '" + v.name + "' is named twice (a sweep point has the name of another variant)");
  }
  for (auto& v : e.variants) {
    v.data_tag = DataTag(v.scenario_sets);
    if (!v.scenario_sets.empty() && e.scenario_file.empty() && sc)
      sink.Add(sc->where, "variants." + v.name,
               "sets scenario keys (scenario." + v.scenario_sets.front().substr(0, v.scenario_sets.front().find('=')) +
                   "): they need scenario: {file: SCENARIO.yaml}");
    if (!v.scenario_sets.empty() && ds)
      sink.Add(ds->where, "variants." + v.name, "sets scenario keys, but the experiment reads one data set (dataset:)");
  }
  // The scenario's own checks for each distinct set of variant scenario keys.
  if (!e.scenario_file.empty() && std::filesystem::is_regular_file(e.scenario_file)) {
    std::set<std::string> checked;
    for (const auto& v : e.variants) {
      if (v.scenario_sets.empty() || !checked.insert(v.data_tag).second) continue;
      std::vector<std::string> sets = e.scenario_sets;
      sets.insert(sets.end(), v.scenario_sets.begin(), v.scenario_sets.end());
      try {
        LoadScenarioFile(e.scenario_file, sets);
      } catch (const ConfigError& err) {
        for (const auto& d : err.diagnostics()) sink.Add(d.where, "variants." + v.name + ": " + d.key_path, d.message);
      }
    }
  }
  if (const Node* c = doc.Find("compare")) {
    if (!c->IsMap()) {
      sink.Add(c->where, "compare", "expected {baseline: VARIANT or [VARIANT, ...], confidence: 0.95}, found " + c->Describe());
    } else {
      config::CheckKeys(*c, {"baseline", "confidence"}, "compare", sink);
      const Node* b = c->Find("baseline");
      std::vector<std::string> names;
      for (const auto& v : e.variants) names.push_back(v.name);
      std::vector<const Node*> given;
      if (b && b->IsScalar()) given.push_back(b);
      else if (b && b->IsSequence() && !b->items.empty())
        for (const auto& i : b->items) given.push_back(&i);
      else
        sink.Add(b ? b->where : c->where, "compare.baseline", "expected the name of a variant, or a list of names");
      for (const Node* g : given) {
        if (!g->IsScalar()) sink.Add(g->where, "compare.baseline", "expected a variant name, found " + g->Describe());
        else if (std::find(names.begin(), names.end(), g->scalar) == names.end())
          sink.Add(g->where, "compare.baseline", "no variant '" + g->scalar + "'" + config::DidYouMean(g->scalar, names));
        else if (std::find(e.baselines.begin(), e.baselines.end(), g->scalar) == e.baselines.end())
          e.baselines.push_back(g->scalar);
      }
      if (const Node* cf = c->Find("confidence"); cf && (!config::ParseDouble(*cf, &e.confidence) || e.confidence <= 0 ||
                                                         e.confidence >= 1))
        sink.Add(cf->where, "compare.confidence", "expected a level between 0 and 1 (e.g. 0.95), found " + cf->Describe());
    }
  }
  if (const Node* b = doc.Find("backend")) {
    if (!b->IsScalar() || (b->scalar != "local" && b->scalar != "slurm"))
      sink.Add(b->where, "backend", "expected local or slurm, found " + b->Describe());
    else e.backend = b->scalar;
  }
  if (const Node* sl = doc.Find("slurm")) ParseSlurm(*sl, &e.slurm, sink);
  if (const Node* m = doc.Find("metrics")) {
    config::CheckKeys(*m, {"body", "frame"}, "metrics", sink);
    if (const Node* b = m->Find("body"); b && b->IsScalar()) e.body = b->scalar;
    if (const Node* f = m->Find("frame"); f && f->IsScalar()) {
      e.frame = f->scalar;
      if (e.frame != "ned" && e.frame != "enu") sink.Add(f->where, "metrics.frame", "expected ned or enu, found " + f->Describe());
    }
  }
  if (const Node* f = doc.Find("figures")) {
    if (!config::ParseBool(*f, &e.figures)) sink.Add(f->where, "figures", "expected true or false, found " + f->Describe());
  }
  sink.ThrowIfAny();
  return e;
}

}  // namespace kestrel
