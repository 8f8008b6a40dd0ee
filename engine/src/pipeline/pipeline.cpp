#include "pipeline/pipeline.hpp"

#include <filesystem>

#include "config/validate.hpp"
#include "estimation/solution_health.hpp"

namespace kestrel {
using config::Child;
using config::Node;

int Pipeline::BodyIndex(const std::string& n) const {
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == n) return static_cast<int>(i);
  return -1;
}

ParamSchema SolverSchema() {
  ParamSchema s;
  s.Int("max_iterations", "", "maximum Levenberg-Marquardt iterations per solve").Default(100).Min(1).Max(100000);
  s.Double("function_tolerance", "", "relative cost change that ends a solve").Default(1e-8).Min(0);
  s.Double("gradient_tolerance", "", "max-norm of the gradient that ends a solve").Default(1e-12).Min(0);
  s.Double("parameter_tolerance", "", "relative step size that ends a solve").Default(1e-10).Min(0);
  s.Enum("linear_solver", {"sparse_normal_cholesky", "sparse_schur", "dense_qr", "dense_normal_cholesky", "iterative_schur", "cgnr"},
         "Ceres linear solver").Default("sparse_normal_cholesky");
  s.Double("initial_trust_region_radius", "", "Levenberg-Marquardt's first trust region of the final solves (larger: "
           "closer to Gauss-Newton steps; Ceres' default, since a start far from the solution or a weakly observed "
           "direction needs the damping)")
      .Default(1e4).Min(0, false);
  s.Int("num_threads", "", "threads for Jacobian evaluation and linear algebra").Default(1).Min(1).Max(256);
  s.Bool("verbose", "print Ceres' per-iteration progress").Default(false);
  return s;
}

ParamSchema UpdateSchema() {
  ParamSchema s;
  s.Double("period_s", "s", "data time between two fixed-lag updates; 0: an update at every new state").Default(0.0).Min(0).Max(3600);
  s.Int("max_iterations", "", "Levenberg-Marquardt iterations of one update").Default(10).Min(1).Max(1000);
  s.Double("max_time_s", "s", "solver time of one update; 0: no limit").Default(0.0).Min(0).Max(3600);
  s.Double("initial_trust_region_radius", "", "Levenberg-Marquardt's first trust region in an update: updates start "
           "from a warm estimate, so nearly Gauss-Newton steps (a small radius crawls on weakly observed directions)")
      .Default(1e12).Min(0, false);
  s.Double("function_tolerance", "", "relative cost change that ends an update (the final solves' is "
           "solver.function_tolerance): an update starts warm, and the last iterations to 1e-8 move the estimate "
           "by far less than its sigma").Default(1e-6).Min(0, false);
  return s;
}

ParamSchema InitializationSchema() {
  ParamSchema s;
  s.Enum("mode", {"fixed_lag", "predict"},
         "fixed_lag: while reading, a fixed-lag pass (window_s, every every_s) keeps the newest states corrected, "
         "and the final solve starts from each state as it left the pass's window; predict: every state "
         "dead-reckoned by its motion model from the first")
      .Default("fixed_lag");
  s.Double("window_s", "s", "the pass's window").Default(10.0).Min(0, false).Max(3600);
  s.Int("min_epochs", "", "the pass's window reaches back at least this many distinct measurement times (of "
        "factors, not motion models), up to max_window_s; 0: window_s alone").Default(4).Min(0).Max(1000);
  s.Double("max_window_s", "s", "the longest window min_epochs can stretch the pass's to").Default(60.0).Min(0, false).Max(3600);
  s.Double("every_s", "s", "data time between two updates of the pass; 0: at every new state").Default(1.0).Min(0).Max(3600);
  s.Int("max_iterations", "", "iterations of each update of the pass").Default(10).Min(1).Max(1000);
  s.Bool("compare_predict", "mode fixed_lag: also solve from the dead-reckoned start and go on from the start whose "
         "solve ends at the lower cost (each start fails on some data: the pass through long gaps between fixes, "
         "dead reckoning through long sensor gaps); costs one more solve").Default(true);
  s.Int("compare_iterations", "", "compare_predict: 0 runs both starts' solves to solver.max_iterations; N > 0 "
        "abandons the dead-reckoned start's solve after N iterations once it both fits past "
        "estimator.health.chi2_per_redundancy and its cost falls too slowly (at its rate of the last 5 iterations) "
        "to reach the first start's within solver.max_iterations (faster, but it can lose a rescue)")
      .Default(0).Min(0).Max(100000);
  return s;
}

ParamSchema EstimatorSchema() {
  ParamSchema s;
  s.Enum("type", {"batch", "fixed_lag"},
         "batch: every state of the run in one sparse solve, started from a fixed-lag pass; "
         "fixed_lag: online, the states of the last window_s solved at each update, older ones marginalised")
      .Default("batch");
  s.Double("window_s", "s", "fixed_lag: states older than the newest by more than this are marginalised")
      .Default(3.0).Min(0, false).Max(3600);
  s.Int("min_epochs", "", "fixed_lag: the window reaches back at least this many distinct measurement times (of "
        "factors, not motion models), up to max_window_s: sparse fixes lengthen it; 0: window_s alone")
      .Default(3).Min(0).Max(1000);
  s.Double("max_window_s", "s", "fixed_lag: the longest window min_epochs can stretch window_s to (bounds the "
           "update's cost when measurements stop)").Default(60.0).Min(0, false).Max(3600);
  s.Struct("update", UpdateSchema(), "fixed_lag: when the smoother updates, and its per-update budget");
  s.Struct("initialization", InitializationSchema(), "batch: where the final solve starts");
  s.Struct("solver", SolverSchema(), "Ceres solver options (the batch solves; the linear solver and tolerances of the updates)");
  s.Int("relinearize_rounds", "", "maximum number of final solves: after each, motion models may re-linearise (e.g. re-preintegrate IMU at new biases) and ask for another; 1 never re-linearises").Default(3).Min(1).Max(100);
  s.Bool("covariance", "batch: marginal covariances of every state (state CSV, summary); fixed_lag: the covariance "
         "of the newest state at each update (real-time state CSV, NEES)").Default(false);
  s.Struct("health", HealthSchema(), "limits of the solution checks (docs/pipeline.md, estimator.health)");
  return s;
}

ParamSchema InitialSchema() {
  ParamSchema s;
  s.Enum("from", {"truth", "values", "sensors"},
         "first state from the body's truth topic, from the values below, or from the sensors (roll, pitch and gyro "
         "bias from the first still_s of motion data, yaw from yaw_from or attitude_rpy_deg, position from "
         "position_from or position, velocity zero)").Default("values");
  s.Double("still_s", "s", "from: sensors: the span of motion data at the start, taken as still").Default(1.0).Min(0, false).Max(600);
  s.String("yaw_from", "from: sensors: a source topic of type orientation or pose whose first measurement gives the yaw").Optional();
  s.String("position_from", "from: sensors: a source topic of type position or pose whose first measurement gives the position").Optional();
  s.String("attitude_from", "from: sensors or truth: a source topic of type orientation or pose whose first measurement "
           "gives the whole attitude (a start in motion, or a truth without attitude)").Optional();
  s.Enum("guess", {"predict", "truth"},
         "initial guess of the later states: predicted by the motion model, or from truth").Default("predict");
  s.Vector("attitude_rpy_deg", 3, "deg", "roll, pitch, yaw of R_WB (values)").Default({0, 0, 0});
  s.Vector("position", 3, "m", "world position (values)").Default({0, 0, 0});
  s.Vector("velocity", 3, "m/s", "world velocity (values)").Default({0, 0, 0});
  s.Vector("accel_bias", 3, "m/s^2", "accelerometer bias, body frame (values and truth)").Default({0, 0, 0});
  s.Vector("gyro_bias", 3, "rad/s", "gyroscope bias, body frame (values and truth)").Default({0, 0, 0});
  return s;
}

ParamSchema PriorSchema() {
  ParamSchema s;
  s.Vector("attitude_deg", 3, "deg", "prior sigma on the first state's attitude (0: none)").Broadcast().Default(0.0).Min(0);
  s.Vector("position", 3, "m", "prior sigma on the first position (0: none)").Broadcast().Default(0.0).Min(0);
  s.Vector("velocity", 3, "m/s", "prior sigma on the first velocity (0: none)").Broadcast().Default(0.0).Min(0);
  s.Vector("accel_bias", 3, "m/s^2", "prior sigma on the first accelerometer bias (0: none)").Broadcast().Default(0.5).Min(0);
  s.Vector("gyro_bias", 3, "rad/s", "prior sigma on the first gyroscope bias (0: none)").Broadcast().Default(0.05).Min(0);
  return s;
}

ParamSchema OutputsSchema() {
  ParamSchema s;
  s.String("dir", "output folder, relative to the working directory; ${name} is the pipeline name").Default("results/${name}");
  s.StringList("trajectory", "trajectory files per body: tum (t x y z qx qy qz qw), csv (with velocity and biases)").Default("tum");
  s.Bool("summary", "write summary.json").Default(true);
  return s;
}

ParamSchema RobustSchema() {
  ParamSchema s;
  s.Enum("loss", {"none", "huber", "cauchy", "tukey", "soft_l1", "arctan"}, "robust loss on the whitened residual").Default("none");
  s.Double("scale", "", "loss scale, in units of the whitened residual (sigmas)").Default(1.0).Min(0, false);
  return s;
}

ParamSchema GateSchema() {
  ParamSchema s;
  s.Double("chi2", "", "reject a measurement whose normalised innovation exceeds this chi-square quantile (probability, e.g. 0.99)").Min(0, false).Max(1, false);
  return s;
}

ParamSchema StatesSchema() {
  ParamSchema s;
  s.Double("rate_hz", "Hz", "states at this fixed rate, from the first motion measurement").Min(1e-3).Max(10000).Optional();
  s.String("follow", "one state at each state time of that body").Optional();
  return s;
}

const std::vector<std::string>& FactorReservedKeys() {
  static const std::vector<std::string> keys = {"plugin", "topic", "body", "between", "enabled",
                                                "robust", "gate", "association", "sensor_frame"};
  return keys;
}

config::Node LoadPipelineTree(const std::string& file, const std::vector<std::string>& overrides) {
  if (!std::filesystem::exists(file))
    throw ConfigError(SourceLocation{file}, "", "pipeline file not found");
  Node tree = config::LoadWithExtends(file);
  for (const auto& o : overrides) config::ApplyOverride(tree, o);
  return tree;
}

std::vector<std::string> PipelinePluginPaths(const Node& tree) {
  std::vector<std::string> out;
  const Node* pp = tree.Find("plugin_paths");
  if (!pp) return out;
  auto add = [&](const Node& n) {
    if (n.IsScalar()) out.push_back(config::ResolvePath(n.scalar, n.where));
  };
  if (pp->IsSequence())
    for (const auto& i : pp->items) add(i);
  else
    add(*pp);
  return out;
}

namespace {

std::string ScalarOr(const Node* n, const std::string& fallback) {
  return n && n->IsScalar() ? n->scalar : fallback;
}

void ReadSensorFrame(const Node& section, const std::string& path, DiagnosticSink& sink, SensorFrameConfig* out) {
  const Node* n = section.Find("sensor_frame");
  if (!n || n->IsNull()) return;
  if (!n->IsScalar() || n->scalar.empty()) {
    sink.Add(n->where, path + ".sensor_frame", "expected the name of a frame (frames: or a body's frame), found " + n->Describe());
    return;
  }
  out->name = NormalizeFrameId(n->scalar);
  out->where = n->where;
}

/// Resolves a section's sensor_frame against the frame tree, for a plugin
/// that must declare that it applies it.
void ResolveSensorFrame(const Pipeline& p, const PluginSection& section, const std::vector<std::string>& body_names,
                        const std::string& path, DiagnosticSink& sink, SensorFrameConfig* sf) {
  if (sf->name.empty() || !section.plugin) return;
  if (!section.plugin->d().takes_sensor_frame) {
    sink.Add(sf->where, path + ".sensor_frame",
             "plugin '" + section.plugin->d().name + "' does not apply a sensor frame (its measurements are taken "
             "in the body or world frame as its description says); remove sensor_frame");
    return;
  }
  std::vector<std::string> frames;
  for (const auto& b : body_names) {
    int i = p.BodyIndex(b);
    if (i < 0) return;  // reported with the body
    frames.push_back(p.bodies[static_cast<std::size_t>(i)].frame);
  }
  std::string why;
  sf->resolved = p.frames.Resolve(sf->name, frames, &why);
  if (!sf->resolved) sink.Add(sf->where, path + ".sensor_frame", why);
}

/// Looks up the plugin named by `section.plugin` (or `source`), checks its
/// role and validates the rest of the section against its schema.
bool ParsePluginSection(const Node& section, const std::string& path, const char* plugin_key,
                        PluginRole role, const std::vector<std::string>& reserved,
                        const PluginRegistry& registry, DiagnosticSink& sink, PluginSection* out) {
  out->where = section.where;
  const Node* pn = section.Find(plugin_key);
  if (!pn || !pn->IsScalar()) {
    sink.Add(pn ? pn->where : section.where, Child(path, plugin_key),
             std::string("expected the name of a ") + PluginRoleName(role) + " plugin" +
                 (pn ? ", found " + pn->Describe() : ", found nothing"));
    return false;
  }
  const LoadedPlugin* lp = registry.Find(pn->scalar);
  if (!lp) {
    std::vector<std::string> names;
    std::string list;
    for (const auto* p : registry.All())
      if (p->d().role == role) {
        names.push_back(p->d().name);
        list += (list.empty() ? "" : ", ") + p->d().name;
      }
    sink.Add(pn->where, Child(path, plugin_key),
             "no " + std::string(PluginRoleName(role)) + " plugin named '" + pn->scalar + "'" +
                 config::DidYouMean(pn->scalar, names) + "; found: " + (list.empty() ? "none" : list));
    return false;
  }
  if (lp->d().role != role) {
    sink.Add(pn->where, Child(path, plugin_key),
             "plugin '" + pn->scalar + "' (" + lp->file + ") is a " + PluginRoleName(lp->d().role) +
                 " plugin, expected a " + PluginRoleName(role) + " plugin");
    return false;
  }
  out->plugin = lp;
  std::set<std::string> res(reserved.begin(), reserved.end());
  res.insert(plugin_key);
  out->params = config::Validate(section, lp->d().schema, path, sink, res);
  return true;
}

void ParseBody(const Node::Entry& e, const PluginRegistry& registry, DiagnosticSink& sink,
               BodyConfig* b) {
  const std::string path = "bodies." + e.key;
  b->name = e.key;
  b->where = e.value.where;
  const Node& n = e.value;
  if (!n.IsMap()) {
    sink.Add(n.where, path, "expected a mapping (kind, motion, states, truth, initial, prior), found " + n.Describe());
    return;
  }
  config::CheckKeys(n, {"kind", "frame", "motion", "states", "truth", "truth_alignment", "initial", "prior"}, path, sink);
  if (const Node* al = n.Find("truth_alignment")) {
    const std::string v = ScalarOr(al, "");
    if (v != "none" && v != "se3" && v != "sim3" && v != "posyaw")
      sink.Add(al->where, path + ".truth_alignment", "expected none, se3, sim3 or posyaw, found " + al->Describe());
    else
      b->truth_alignment = v;
  }
  b->frame = e.key;
  if (const Node* fr = n.Find("frame")) {
    if (!fr->IsScalar() || fr->scalar.empty())
      sink.Add(fr->where, path + ".frame", "expected the name of the body's frame (e.g. base_link), found " + fr->Describe());
    else
      b->frame = NormalizeFrameId(fr->scalar);
  }
  std::string kind = ScalarOr(n.Find("kind"), "nav");
  if (kind != "nav" && kind != "position")
    sink.Add(n.Find("kind")->where, path + ".kind", "expected nav or position, found '" + kind + "'");
  b->position_only = kind == "position";
  if (const Node* m = n.Find("motion")) {
    if (!m->IsMap()) {
      sink.Add(m->where, path + ".motion", "expected a mapping {plugin, topic, ...}, found " + m->Describe());
    } else {
      MotionConfig mc;
      const Node* t = m->Find("topic");
      if (!t || !t->IsScalar())
        sink.Add(t ? t->where : m->where, path + ".motion.topic", "expected the motion model's topic name");
      else {
        mc.topic = t->scalar;
        mc.topic_where = t->where;
      }
      ReadSensorFrame(*m, path + ".motion", sink, &mc.sensor_frame);
      if (ParsePluginSection(*m, path + ".motion", "plugin", PluginRole::kMotionModel, {"topic", "sensor_frame"},
                             registry, sink, &mc))
        b->motion = std::move(mc);
    }
    if (b->position_only)
      sink.Add(m->where, path + ".motion", "a body of kind position has no motion model");
  }
  Node empty = Node::Map(n.where);
  const Node* st = n.Find("states");
  Params states = config::Validate(st ? *st : empty, StatesSchema(), path + ".states", sink);
  if (states.Has("rate_hz")) b->rate_hz = states.Double("rate_hz");
  if (states.Has("follow")) b->follow = states.String("follow");
  if (b->rate_hz > 0 && !b->follow.empty())
    sink.Add(st->where, path + ".states", "give either rate_hz or follow, not both");
  if (b->rate_hz <= 0 && b->follow.empty())
    sink.Add(st ? st->where : n.where, path + ".states", "expected rate_hz (Hz) or follow (a body name)");
  if (!b->follow.empty() && b->motion)
    sink.Add(st->where, path + ".states.follow",
             "a body with a motion model places its own states (states: {rate_hz: ...}); follow is for bodies without one");
  if (b->rate_hz > 0 && !b->motion)
    sink.Add(st->where, path + ".states.rate_hz", "states at a fixed rate need a motion model (bodies." + e.key + ".motion); use follow instead");
  if (const Node* t = n.Find("truth")) {
    if (!t->IsScalar()) sink.Add(t->where, path + ".truth", "expected a topic name, found " + t->Describe());
    else {
      b->truth_topic = t->scalar;
      b->truth_where = t->where;
    }
  }
  const Node* in = n.Find("initial");
  b->initial = config::Validate(in ? *in : empty, InitialSchema(), path + ".initial", sink);
  const Node* pr = n.Find("prior");
  b->prior = config::Validate(pr ? *pr : empty, PriorSchema(), path + ".prior", sink);
  if (b->initial.String("from") == "sensors" && !b->motion)
    sink.Add(in ? in->where : n.where, path + ".initial.from",
             "from: sensors reads the body's motion data (an IMU): the body has no motion model");
  if (b->initial.Has("attitude_from") && b->initial.String("from") == "values")
    sink.Add(b->initial.Where("attitude_from"), path + ".initial.attitude_from",
             "attitude_from is read with from: sensors or from: truth");
  if (b->initial.Has("attitude_from") && b->initial.Has("yaw_from"))
    sink.Add(b->initial.Where("yaw_from"), path + ".initial.yaw_from", "give attitude_from or yaw_from, not both");
  if (b->initial.String("from") != "sensors")
    for (const char* k : {"yaw_from", "position_from"})
      if (b->initial.Has(k))
        sink.Add(b->initial.Where(k), path + ".initial." + k, std::string(k) + " is read only with from: sensors");
  if (b->initial.Has("from") && b->truth_topic.empty() &&
      (b->initial.String("from") == "truth" || b->initial.String("guess") == "truth"))
    sink.Add(in ? in->where : n.where, path + ".initial",
             "initial values from truth need a truth topic (bodies." + e.key + ".truth)");
}

void ParseFactor(const Node::Entry& e, const Pipeline& p, const PluginRegistry& registry,
                 DiagnosticSink& sink, FactorConfig* f) {
  const std::string path = "factors." + e.key;
  f->name = e.key;
  const Node& n = e.value;
  if (!n.IsMap()) {
    sink.Add(n.where, path, "expected a mapping {plugin, topic, body, ...}, found " + n.Describe());
    return;
  }
  bool ok = ParsePluginSection(n, path, "plugin", PluginRole::kFactor, FactorReservedKeys(), registry, sink, f);
  ReadSensorFrame(n, path, sink, &f->sensor_frame);
  if (const Node* en = n.Find("enabled")) {
    if (!config::ParseBool(*en, &f->enabled))
      sink.Add(en->where, path + ".enabled", "expected true or false, found " + en->Describe());
  }
  if (const Node* t = n.Find("topic")) {
    if (!t->IsScalar()) sink.Add(t->where, path + ".topic", "expected a topic name, found " + t->Describe());
    f->topic = ScalarOr(t, "");
    f->topic_where = t->where;
  }
  const Node* body = n.Find("body");
  const Node* between = n.Find("between");
  if (body && between) sink.Add(between->where, path + ".between", "give either body or between, not both");
  if (body) {
    if (!body->IsScalar()) sink.Add(body->where, path + ".body", "expected a body name, found " + body->Describe());
    else f->bodies = {body->scalar};
    f->bodies_where = body->where;
  } else if (between) {
    f->bodies_where = between->where;
    if (!between->IsSequence() || between->items.size() != 2) {
      sink.Add(between->where, path + ".between", "expected a list of two body names, found " + between->Describe());
    } else {
      for (const auto& i : between->items) f->bodies.push_back(ScalarOr(&i, ""));
      if (f->bodies[0] == f->bodies[1])
        sink.Add(between->where, path + ".between", "expected two different bodies, found '" + f->bodies[0] + "' twice");
    }
  } else {
    sink.Add(n.where, path, "expected body: <name> or between: [<name>, <name>]");
  }
  for (const auto& b : f->bodies) {
    if (p.BodyIndex(b) < 0) {
      std::vector<std::string> names;
      for (const auto& bb : p.bodies) names.push_back(bb.name);
      sink.Add(f->bodies_where, path + (body ? ".body" : ".between"),
               "no body named '" + b + "'" + config::DidYouMean(b, names) + " in bodies");
    }
  }
  Node empty = Node::Map(n.where);
  const Node* rb = n.Find("robust");
  Params robust = config::Validate(rb ? *rb : empty, RobustSchema(), path + ".robust", sink);
  if (robust.Has("loss")) f->loss = robust.String("loss");
  if (robust.Has("scale")) f->loss_scale = robust.Double("scale");
  if (const Node* g = n.Find("gate"); g && !g->IsNull()) {
    Params gate = config::Validate(*g, GateSchema(), path + ".gate", sink);
    if (gate.Has("chi2")) f->gate_probability = gate.Double("chi2");
  }
  if (const Node* a = n.Find("association")) {
    std::string v = ScalarOr(a, "");
    if (v != "exact" && v != "nearest")
      sink.Add(a->where, path + ".association", "expected exact or nearest, found " + a->Describe());
    f->nearest = v == "nearest";
  }
  if (ok && f->plugin->d().accepted_types.empty() && n.Find("topic"))
    sink.Add(n.Find("topic")->where, path + ".topic",
             "plugin '" + f->plugin->d().name + "' consumes no topic; remove topic");
}

}  // namespace

Pipeline ParsePipeline(const Node& tree, const std::string& file, const PluginRegistry& registry) {
  Pipeline p;
  p.file = file;
  p.tree = tree;
  DiagnosticSink sink;
  const std::vector<std::string> top = {"kestrel", "name", "description", "plugin_paths", "data",
                                        "frame", "frames", "streams", "variables", "bodies", "estimator", "factors", "outputs"};
  config::CheckKeys(tree, top, "", sink);

  const Node* ver = tree.Find("kestrel");
  std::int64_t v = 0;
  if (!ver) sink.Add(tree.where, "kestrel", "missing: the DSL version (kestrel: 1) must be the first key");
  else if (!config::ParseInt(*ver, &v) || v != kPipelineDslVersion)
    sink.Add(ver->where, "kestrel", "expected DSL version 1, found " + ver->Describe());

  const Node* name = tree.Find("name");
  if (!name || !name->IsScalar() || name->scalar.empty())
    sink.Add(name ? name->where : tree.where, "name", "expected a pipeline name (used for the output folder)");
  else
    p.name = name->scalar;
  p.plugin_paths = PipelinePluginPaths(tree);
  if (const Node* pp = tree.Find("plugin_paths")) {
    auto check = [&](const Node& n) {
      if (!n.IsScalar()) sink.Add(n.where, "plugin_paths", "expected a folder path, found " + n.Describe());
      else if (!std::filesystem::is_directory(config::ResolvePath(n.scalar, n.where)))
        sink.Add(n.where, "plugin_paths", "folder not found: " + config::ResolvePath(n.scalar, n.where));
    };
    if (pp->IsSequence()) for (const auto& i : pp->items) check(i);
    else check(*pp);
  }

  if (const Node* fr = tree.Find("frame")) {
    p.frame = ScalarOr(fr, "");
    if (p.frame != "enu" && p.frame != "ned")
      sink.Add(fr->where, "frame", "expected enu or ned, found " + fr->Describe());
  }

  const Node* data = tree.Find("data");
  if (!data || !data->IsMap())
    sink.Add(data ? data->where : tree.where, "data", "expected a mapping {source: <data source plugin>, ...}");
  else
    ParsePluginSection(*data, "data", "source", PluginRole::kDataSource, {}, registry, sink, &p.data);

  if (const Node* streams = tree.Find("streams"); streams && !streams->IsNull()) {
    if (!streams->IsMap()) {
      sink.Add(streams->where, "streams", "expected a mapping of stream names to {plugin, input, ...}, found " +
                                              streams->Describe());
    } else {
      for (const auto& e : streams->entries) {
        const std::string path = "streams." + e.key;
        StreamConfig sc;
        sc.name = e.key;
        if (!e.value.IsMap()) {
          sink.Add(e.value.where, path, "expected a mapping {plugin, input, ...}, found " + e.value.Describe());
          continue;
        }
        const Node* in = e.value.Find("input");
        if (!in || !in->IsScalar() || in->scalar.empty())
          sink.Add(in ? in->where : e.value.where, path + ".input", "expected the name of the topic the stream reads");
        else {
          sc.input = in->scalar;
          sc.input_where = in->where;
          if (sc.input == sc.name) sink.Add(in->where, path + ".input", "a stream cannot read itself");
        }
        if (const Node* ref = e.value.Find("reference"); ref && !ref->IsNull()) {
          if (!ref->IsScalar() || ref->scalar.empty())
            sink.Add(ref->where, path + ".reference", "expected the name of a flag topic to compare the stream with");
          else {
            sc.reference = ref->scalar;
            sc.reference_where = ref->where;
          }
        }
        if (ParsePluginSection(e.value, path, "plugin", PluginRole::kStreamProcessor, {"input", "reference"}, registry,
                               sink, &sc))
          p.streams.push_back(std::move(sc));
      }
    }
  }

  p.variables = ParseVariables(tree.Find("variables"), sink);

  const Node* bodies = tree.Find("bodies");
  if (!bodies || !bodies->IsMap() || bodies->entries.empty()) {
    sink.Add(bodies ? bodies->where : tree.where, "bodies", "expected a mapping of body names to bodies");
  } else {
    for (const auto& e : bodies->entries) {
      BodyConfig b;
      ParseBody(e, registry, sink, &b);
      p.bodies.push_back(std::move(b));
    }
    for (const auto& b : p.bodies)
      if (!b.follow.empty()) {
        int fi = p.BodyIndex(b.follow);
        if (fi < 0 || b.follow == b.name)
          sink.Add(b.where, "bodies." + b.name + ".states.follow", "expected another body's name, found '" + b.follow + "'");
        else if (p.bodies[fi].rate_hz <= 0)
          sink.Add(b.where, "bodies." + b.name + ".states.follow", "body '" + b.follow + "' must have states at a fixed rate");
      }
  }
  {
    std::vector<std::string> body_frames;
    for (const auto& b : p.bodies) {
      for (std::size_t j = 0; j < body_frames.size(); ++j)
        if (body_frames[j] == b.frame)
          sink.Add(b.where, "bodies." + b.name + ".frame",
                   "frame '" + b.frame + "' is already the frame of body '" + p.bodies[j].name + "'");
      body_frames.push_back(b.frame);
    }
    p.frames = FrameTree::Parse(tree.Find("frames"), body_frames, sink);
    // A motion model that declares gravity: its sign must fit the world frame (z up in enu, down in
    // ned), which the start from sensors and the altimeter-style factors rely on.
    for (const auto& b : p.bodies) {
      if (!b.motion || !b.motion->params.Has("gravity")) continue;
      const Eigen::VectorXd g = b.motion->params.Vector("gravity");
      if (g.size() != 3 || g.head<2>().norm() > 0.1 * std::abs(g.z())) continue;  // not along z: not ours to judge
      const bool down_is_minus_z = g.z() < 0;  // enu: gravity points to -z
      if ((p.frame == "enu") != down_is_minus_z)
        sink.Add(b.motion->params.Where("gravity"), "bodies." + b.name + ".motion.gravity",
                 "gravity " + config::ShortNumber(g.z()) + " along z does not fit frame: " + p.frame + " (z " +
                     (p.frame == "enu" ? "up: gravity [0, 0, -9.81]" : "down: gravity [0, 0, 9.81]") +
                     "); fix the sign or set frame: " + (p.frame == "enu" ? "ned" : "enu"));
    }
    for (auto& b : p.bodies)
      if (b.motion)
        ResolveSensorFrame(p, *b.motion, {b.name}, "bodies." + b.name + ".motion", sink, &b.motion->sensor_frame);
  }

  Node empty = Node::Map(tree.where);
  const Node* est = tree.Find("estimator");
  p.estimator = config::Validate(est ? *est : empty, EstimatorSchema(), "estimator", sink);

  if (const Node* factors = tree.Find("factors")) {
    if (!factors->IsMap()) {
      sink.Add(factors->where, "factors", "expected a mapping of factor instance names, found " + factors->Describe());
    } else {
      for (const auto& e : factors->entries) {
        FactorConfig f;
        ParseFactor(e, p, registry, sink, &f);
        ResolveSensorFrame(p, f, f.bodies, "factors." + e.key, sink, &f.sensor_frame);
        p.factors.push_back(std::move(f));
      }
    }
  }

  const Node* out = tree.Find("outputs");
  p.outputs = config::Validate(out ? *out : empty, OutputsSchema(), "outputs", sink);
  if (p.outputs.Has("trajectory"))
    for (const auto& t : p.outputs.StringList("trajectory"))
      if (t != "tum" && t != "csv")
        sink.Add(p.outputs.Where("trajectory"), "outputs.trajectory", "expected tum and/or csv, found '" + t + "'");
  if (p.outputs.Has("dir")) {
    std::string dir = p.outputs.String("dir");
    for (std::size_t pos; (pos = dir.find("${name}")) != std::string::npos;) dir.replace(pos, 7, p.name);
    p.output_dir = dir;
  }
  sink.ThrowIfAny();
  return p;
}

}  // namespace kestrel
