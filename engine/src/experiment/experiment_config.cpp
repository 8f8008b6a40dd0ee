#include "experiment/experiment_config.hpp"

#include <filesystem>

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

ExperimentConfig LoadExperiment(const std::string& file) {
  if (!std::filesystem::exists(file)) throw ConfigError(SourceLocation{file}, "", "experiment file not found");
  const Node doc = config::LoadYamlFile(file);
  DiagnosticSink sink;
  ExperimentConfig e;
  e.file = file;
  config::CheckKeys(doc, {"kestrel_experiment", "name", "description", "pipeline", "dataset", "scenario", "seeds",
                          "data_key", "data_file", "variants", "metrics", "figures"},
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
      if (entry.key.find('/') != std::string::npos || entry.key.empty())
        sink.Add(entry.key_where, path, "a variant name must be usable as a folder name");
      if (entry.value.IsNull()) {  // the base pipeline as it is
      } else if (!entry.value.IsMap()) {
        sink.Add(entry.value.where, path, "expected {set: {...}, description: ...}, found " + entry.value.Describe());
      } else {
        config::CheckKeys(entry.value, {"set", "description"}, path, sink);
        if (const Node* d = entry.value.Find("description"); d && d->IsScalar()) var.description = d->scalar;
        if (const Node* set = entry.value.Find("set")) {
          if (!set->IsMap()) sink.Add(set->where, path + ".set", "expected a mapping of key.path: value");
          else
            for (const auto& kv : set->entries) SetAtPath(var.overrides, kv.key, kv.value);
        }
      }
      e.variants.push_back(std::move(var));
    }
  }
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
