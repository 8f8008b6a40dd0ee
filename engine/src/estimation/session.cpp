#include "estimation/session.hpp"
#include "graph/variable_prior.hpp"

#include <boost/math/distributions/chi_squared.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "estimation/state_prior.hpp"
#include "kestrel/so3.hpp"

namespace kestrel {

namespace {

std::unique_ptr<ceres::LossFunction> MakeLoss(const std::string& loss, double a) {
  if (loss == "huber") return std::make_unique<ceres::HuberLoss>(a);
  if (loss == "cauchy") return std::make_unique<ceres::CauchyLoss>(a);
  if (loss == "tukey") return std::make_unique<ceres::TukeyLoss>(a);
  if (loss == "soft_l1") return std::make_unique<ceres::SoftLOneLoss>(a);
  if (loss == "arctan") return std::make_unique<ceres::ArctanLoss>(a);
  return nullptr;
}

bool AcceptsType(const PluginDescriptor& d, const std::string& type) {
  for (const auto& t : d.accepted_types)
    if (t == type) return true;
  return false;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

Session::Session(const Pipeline& pipeline) : pipeline_(pipeline) {}

Session::~Session() {
  // The estimator (its Ceres problem points into the graph) goes first, then
  // plugin-made objects, before anything else (the libraries stay loaded).
  estimator_.reset();
  graph_ = Graph();
  pending_.clear();
  for (auto& i : instances_) i.plugin.reset();
  for (auto& b : bodies_) b.motion.reset();
  source_.reset();
}

void Session::Prepare() {
  if (prepared_) return;
  prepared_ = true;
  DiagnosticSink sink;
  auto collect = [&](const ConfigError& e) {
    for (const auto& d : e.diagnostics()) sink.Add(d);
  };
  SourceSetup ss{pipeline_.data.params};
  try {
    source_ = pipeline_.data.plugin->d().make_source(ss);
  } catch (const ConfigError& e) {
    collect(e);
    sink.ThrowIfAny();  // nothing else can be checked without the source
  }
  std::map<std::string, TopicInfo> topics;
  for (const auto& t : source_->Topics()) topics[t.name] = t;
  std::vector<std::string> topic_names;
  for (const auto& t : topics) topic_names.push_back(t.first);
  // Derived streams, in file order: each reads a source topic or an earlier stream.
  for (const auto& sc : pipeline_.streams) {
    const std::string key = "streams." + sc.name;
    const PluginDescriptor& d = sc.plugin->d();
    if (topics.count(sc.name)) {
      sink.Add(sc.where, key, "the data source already has a topic '" + sc.name + "': name the stream otherwise");
      continue;
    }
    auto in = topics.find(sc.input);
    if (in == topics.end()) {
      sink.Add(sc.input_where, key + ".input",
               "no topic '" + sc.input + "' (a source topic, or a stream declared above this one); topics: " +
                   Join(topic_names));
      continue;
    }
    if (!d.accepted_types.empty() && !AcceptsType(d, in->second.type)) {
      sink.Add(sc.input_where, key + ".input",
               "topic '" + sc.input + "' carries " + in->second.type + " measurements; plugin '" + d.name +
                   "' accepts " + Join(d.accepted_types));
      continue;
    }
    StreamRuntime sr;
    sr.cfg = &sc;
    sr.type = d.output_type.empty() ? in->second.type : d.output_type;
    sr.stats = {sc.name, d.name, sc.input};
    try {
      sr.processor = d.make_stream(StreamSetup{sc.name, sc.input, in->second.type, sc.params});
    } catch (const ConfigError& e) {
      collect(e);
      continue;
    }
    if (!sc.reference.empty()) {
      auto ref = topics.find(sc.reference);
      if (ref == topics.end() || ref->second.type != "flag" || sr.type != "flag" || sc.reference == sc.name) {
        sink.Add(sc.reference_where, key + ".reference",
                 sr.type != "flag" ? "the stream emits " + sr.type + " measurements; only a flag stream has a reference"
                 : sc.reference == sc.name ? "a stream cannot be its own reference"
                 : ref == topics.end()
                     ? "no topic '" + sc.reference + "' (a source topic, or a stream declared above this one); topics: " +
                           Join(topic_names)
                     : "topic '" + sc.reference + "' carries " + ref->second.type + " measurements; a reference is a flag topic");
        continue;
      }
      sr.agreement.emplace(sc.reference);
      routes_[sc.reference].push_back({Consumer::kStreamReference, static_cast<int>(streams_.size())});
    }
    routes_[sc.input].push_back({Consumer::kStream, static_cast<int>(streams_.size())});
    topics[sc.name] = TopicInfo{sc.name, sr.type, key, in->second.frame_id};
    topic_names.push_back(sc.name);
    streams_.push_back(std::move(sr));
  }
  auto find_topic = [&](const std::string& topic, const SourceLocation& where,
                        const std::string& key) -> const TopicInfo* {
    auto it = topics.find(topic);
    if (it == topics.end()) {
      sink.Add(where, key, "the data source has no topic '" + topic + "'" +
                               "; its topics: " + (topic_names.empty() ? "none" : Join(topic_names)));
      return nullptr;
    }
    return &it->second;
  };

  for (const auto& bc : pipeline_.bodies) {
    BodyRuntime br;
    br.cfg = &bc;
    graph_.AddBody(bc.name, bc.position_only);
    if (bc.rate_hz > 0) br.period = FromSeconds(1.0 / bc.rate_hz);
    bodies_.push_back(std::move(br));
  }
  // Variables beyond the states: in the graph before the motion models and
  // factors that name them.
  // Plugins may declare their own (FactorSetup::DeclareVariable) as they are made.
  std::vector<VariableDecl> decls = pipeline_.variables;
  std::vector<VariableInfo> variables;
  for (auto& vd : decls) variables.push_back(vd.info = graph_.variable(graph_.AddVariable(vd.info, vd.initial)).info);
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    BodyRuntime& br = bodies_[b];
    const BodyConfig& bc = *br.cfg;
    const std::string key = "bodies." + bc.name;
    if (bc.motion) {
      const TopicInfo* t = find_topic(bc.motion->topic, bc.motion->topic_where, key + ".motion.topic");
      if (t && !AcceptsType(bc.motion->plugin->d(), t->type))
        sink.Add(bc.motion->topic_where, key + ".motion.topic",
                 "topic '" + t->name + "' carries " + t->type + " measurements; plugin '" +
                     bc.motion->plugin->d().name + "' accepts " + Join(bc.motion->plugin->d().accepted_types));
      if (t && bc.initial.String("from") == "sensors" && t->origin.rfind("streams.", 0) == 0)
        sink.Add(bc.motion->topic_where, key + ".motion.topic",
                 "'" + t->name + "' is a derived stream; initial.from: sensors reads the start of a source topic "
                 "(give the motion model the source's IMU topic, or start from values)");
      if (t && !t->frame_id.empty() && bc.motion->plugin->d().takes_sensor_frame) {
        const SensorFrameConfig& sf = bc.motion->sensor_frame;
        const std::string why = FrameIdMismatch(t->frame_id, sf, {bc.name}, key + ".motion");
        if (!why.empty())
          sink.Add(sf.name.empty() ? bc.motion->topic_where : sf.where, key + (sf.name.empty() ? ".motion.topic" : ".motion.sensor_frame"),
                   "topic '" + t->name + "': its first message's " + why);
      }
      if (t) {
        MotionSetup ms{bc.name, static_cast<int>(b), t->name, t->type, bc.motion->params,
                       bc.motion->sensor_frame.resolved};
        ms.variables = variables;
        try {
          br.motion = bc.motion->plugin->d().make_motion(ms);
        } catch (const ConfigError& e) {
          collect(e);
        }
        routes_[t->name].push_back({Consumer::kMotion, static_cast<int>(b)});
      }
      br.motion_instance = static_cast<int>(stats_.size());
      stats_.push_back({bc.name + ".motion", bc.motion->plugin->d().name, "motion"});
      instances_.push_back({});
    }
    if (!bc.truth_topic.empty()) {
      const TopicInfo* t = find_topic(bc.truth_topic, bc.truth_where, key + ".truth");
      if (t && t->type != "pose" && t->type != "position")
        sink.Add(bc.truth_where, key + ".truth",
                 "truth topic '" + t->name + "' must carry pose or position measurements, found " + t->type);
      if (t) routes_[t->name].push_back({Consumer::kTruth, static_cast<int>(b)});
    }
    for (const auto& [k, types] : std::vector<std::pair<std::string, std::vector<std::string>>>{
             {"yaw_from", {"orientation", "pose"}}, {"position_from", {"position", "pose"}},
             {"attitude_from", {"orientation", "pose"}}}) {
      if (!bc.initial.Has(k)) continue;
      const std::string topic = bc.initial.String(k);
      const TopicInfo* t = find_topic(topic, bc.initial.Where(k), key + ".initial." + k);
      if (t && std::find(types.begin(), types.end(), t->type) == types.end())
        sink.Add(bc.initial.Where(k), key + ".initial." + k,
                 "topic '" + topic + "' carries " + t->type + " measurements; expected " + Join(types));
      if (t && pipeline_.data.plugin && t->origin.rfind("streams.", 0) == 0)
        sink.Add(bc.initial.Where(k), key + ".initial." + k,
                 "'" + topic + "' is a derived stream; the start reads a source topic");
    }
    if (!bc.follow.empty()) bodies_[pipeline_.BodyIndex(bc.follow)].followers.push_back(static_cast<int>(b));
  }

  for (const auto& fc : pipeline_.factors) {
    if (!fc.enabled) continue;
    const PluginDescriptor& d = fc.plugin->d();
    const std::string key = "factors." + fc.name;
    FactorSetup fs;
    fs.instance = fc.name;
    fs.bodies = fc.bodies;
    for (const auto& b : fc.bodies) fs.body_ids.push_back(pipeline_.BodyIndex(b));
    fs.params = fc.params;
    fs.sensor_frame = fc.sensor_frame.resolved;
    fs.variables = variables;
    fs.declare_variable = [&, instance = fc.name](const VariableRequest& request) {
      VariableDecl vd = VariableFromRequest(request, instance);
      for (const auto& v : variables)
        if (v.name == vd.info.name) throw PluginError("factor '" + instance + "': variable '" + v.name + "' declared twice");
      vd.info = graph_.variable(graph_.AddVariable(vd.info, vd.initial)).info;
      variables.push_back(vd.info);
      decls.push_back(vd);
      return vd.info;
    };
    if (!d.accepted_types.empty()) {
      if (fc.topic.empty()) {
        sink.Add(fc.where, key + ".topic", "plugin '" + d.name + "' needs a topic of type " + Join(d.accepted_types));
        continue;
      }
      const TopicInfo* t = find_topic(fc.topic, fc.topic_where, key + ".topic");
      if (!t) continue;
      if (!AcceptsType(d, t->type)) {
        sink.Add(fc.topic_where, key + ".topic",
                 "topic '" + t->name + "' carries " + t->type + " measurements; plugin '" + d.name +
                     "' accepts " + Join(d.accepted_types));
        continue;
      }
      if (!t->frame_id.empty() && d.takes_sensor_frame) {
        const SensorFrameConfig& sf = fc.sensor_frame;
        const std::string why = FrameIdMismatch(t->frame_id, sf, fc.bodies, key);
        if (!why.empty())
          sink.Add(sf.name.empty() ? fc.topic_where : sf.where, key + (sf.name.empty() ? ".topic" : ".sensor_frame"),
                   "topic '" + t->name + "': its first message's " + why);
      }
      fs.topic = t->name;
      fs.topic_type = t->type;
    }
    Instance inst;
    inst.cfg = &fc;
    try {
      inst.plugin = d.make_factor(fs);
    } catch (const ConfigError& e) {
      collect(e);
      continue;
    }
    inst.loss = MakeLoss(fc.loss, fc.loss_scale);
    inst.gate = fc.gate_probability;
    inst.nearest = fc.nearest;
    int index = static_cast<int>(instances_.size());
    if (!fs.topic.empty()) routes_[fs.topic].push_back({Consumer::kFactor, index});
    instances_.push_back(std::move(inst));
    stats_.push_back({fc.name, d.name, "factor"});
  }
  sink.ThrowIfAny();
  estimator_ = MakeEstimator(pipeline_);
  report_.estimator = pipeline_.estimator.String("type");
  for (const VariableDecl& vd : decls) {
    if (!vd.prior) continue;
    current_instance_ = static_cast<int>(stats_.size());
    stats_.push_back({"variables." + vd.info.name + ".prior", "(engine)", "prior"});
    instances_.push_back({});
    AddOn({}, std::make_unique<VariablePrior>(vd.info.id, vd.info.kind, vd.prior->mean, vd.prior->sigma), nullptr);
  }
  current_instance_ = -1;
  const std::vector<std::string> formats = pipeline_.outputs.StringList("trajectory");
  auto wants = [&](const char* f) { return std::find(formats.begin(), formats.end(), f) != formats.end(); };
  archive_.SetFormats(wants("tum"), wants("csv"));
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const std::string& a = bodies_[b].cfg->truth_alignment;
    archive_.SetAlignment(static_cast<int>(b), a == "se3"    ? Alignment::kSe3
                                               : a == "sim3"   ? Alignment::kSim3
                                               : a == "posyaw" ? Alignment::kPosYaw
                                                               : Alignment::kNone);
  }
  report_.health = std::make_shared<SolutionHealth>(pipeline_.estimator.Struct("health"), pipeline_.bodies);
  // Motion models first on a shared topic: factors at a stamp may predict from it.
  for (auto& r : routes_)
    std::stable_sort(r.second.begin(), r.second.end(),
                     [](const Consumer& a, const Consumer& b) { return a.kind < b.kind; });
}

void Session::Run() {
  auto t0 = std::chrono::steady_clock::now();
  Prepare();
  initialised_.assign(bodies_.size(), 0);
  Time previous = std::numeric_limits<Time>::min();
  std::string previous_origin;
  PreRead();
  while (auto m = NextMeasurement()) {
    if (m->stamp < previous)
      throw DataError(m->origin + ": stamp " + FormatSeconds(m->stamp) +
                      " s is earlier than the previous measurement's (" + previous_origin +
                      "); the data source must deliver measurements in time order");
    if (report_.measurements == 0) report_.first_stamp = m->stamp;
    report_.last_stamp = m->stamp;
    previous = m->stamp;
    previous_origin = m->origin;
    ++report_.measurements;
    CreateStatesUpTo(*m);
    if (estimator_->Stopped()) break;  // diverged: the health report says why
    Deliver(*m);
  }
  if (!estimator_->Stopped()) {
    for (std::size_t i = 0; i < streams_.size() && !estimator_->Stopped(); ++i) RunStream(i, nullptr);
    data_done_ = true;
    CreateFinalStates();
    for (std::size_t i = 0; i < instances_.size(); ++i) {
      if (!instances_[i].plugin) continue;
      current_instance_ = static_cast<int>(i);
      instances_[i].plugin->Finish(*this);
    }
    for (auto& r : pending_) TryResolve(r, true);
    pending_.clear();
  }
  report_.read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  estimator_->Finish(*this);
  ArchiveRemaining();
  report_.instances = stats_;
  for (auto& s : streams_) {
    if (s.agreement) {
      s.agreement->Finish();
      s.stats.agreement = s.agreement->counts();
    }
    report_.streams.push_back(s.stats);
  }
  report_.source_dropped = source_->Dropped();
  for (int id = 0; id < graph_.NumVariables(); ++id) {
    const GraphVariable& v = graph_.variable(id);
    VariableEstimate e;
    e.info = v.info;
    e.value.assign(v.value.begin(), v.value.begin() + v.ambient);
    e.initial = v.initial;
    if (static_cast<std::size_t>(id) < report_.variable_sigmas.size()) e.sigma = report_.variable_sigmas[id];
    report_.variables.push_back(std::move(e));
  }
  report_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void Session::Deliver(const Measurement& m) {
  auto it = routes_.find(m.topic);
  if (it == routes_.end()) return;
  for (const Consumer& c : it->second) {
    switch (c.kind) {
      case Consumer::kMotion: {
        BodyRuntime& br = bodies_[c.index];
        if (!m.frame_id.empty() && br.cfg->motion->plugin->d().takes_sensor_frame)
          CheckFrameId(m, br.cfg->motion->sensor_frame, {br.cfg->name}, "bodies." + br.cfg->name + ".motion");
        if (!br.started && br.truth_first && *br.truth_first > m.stamp) {
          // The first state needs the truth at its time: the states start at the first motion
          // sample the truth covers (motion data that starts a few ms early is not an error).
          ++stats_[br.motion_instance].measurements;
          ++stats_[br.motion_instance].skipped["before the truth's first sample (initial.from: truth)"];
          break;
        }
        if (!br.started) {
          br.started = true;
          br.next_stamp = m.stamp + br.period;
          NewState(c.index, m.stamp);
        }
        br.motion->OnMeasurement(m);
        br.last_motion_stamp = m.stamp;
        ++stats_[br.motion_instance].measurements;
        break;
      }
      case Consumer::kFactor:
        if (!m.frame_id.empty() && instances_[c.index].cfg->plugin->d().takes_sensor_frame)
          CheckFrameId(m, instances_[c.index].cfg->sensor_frame, instances_[c.index].cfg->bodies,
                       "factors." + instances_[c.index].cfg->name);
        ++stats_[c.index].measurements;
        current_instance_ = c.index;
        instances_[c.index].plugin->OnMeasurement(m, *this);
        break;
      case Consumer::kTruth:
        bodies_[c.index].truth.Add(m);
        break;
      case Consumer::kStream:
        RunStream(static_cast<std::size_t>(c.index), &m);
        break;
      case Consumer::kStreamReference:
        streams_[c.index].agreement->Reference(m);
        break;
    }
  }
}

void Session::RunStream(std::size_t index, const Measurement* input) {
  struct Collect final : StreamOutput {
    std::vector<Measurement> out;
    StreamStats* stats = nullptr;
    void Emit(Measurement m) override { out.push_back(std::move(m)); }
    void Drop(const Measurement&, const std::string& reason) override { ++stats->dropped[reason]; }
  } sink;
  StreamRuntime& sr = streams_[index];
  sink.stats = &sr.stats;
  if (input) {
    ++sr.stats.measurements;
    sr.processor->OnMeasurement(*input, sink);
  } else {
    sr.processor->Finish(sink);
  }
  const std::string via = " via streams." + sr.cfg->name;
  for (Measurement& m : sink.out) {
    if ((input && m.stamp > input->stamp) || m.stamp < sr.last)
      throw PluginError("stream processor '" + sr.cfg->plugin->d().name + "' (streams." + sr.cfg->name +
                        ") emitted a measurement at " + FormatSeconds(m.stamp) + " s, " +
                        (m.stamp < sr.last ? "before its previous one (" + FormatSeconds(sr.last) + " s)"
                                           : "after the input it was processing (" + FormatSeconds(input->stamp) + " s)"));
    sr.last = m.stamp;
    m.topic = sr.cfg->name;
    m.type = sr.type;
    if (const MeasurementType* mt = FindMeasurementType(sr.type);
        mt && mt->label_field.empty() && m.values.size() != static_cast<Eigen::Index>(mt->fields.size()))
      throw PluginError("stream processor '" + sr.cfg->plugin->d().name + "' (streams." + sr.cfg->name + ") emitted " +
                        std::to_string(m.values.size()) + " values for type " + sr.type + ", which has " +
                        std::to_string(mt->fields.size()));
    if (m.origin.find(via) == std::string::npos) m.origin += via;
    ++sr.stats.emitted;
    if (sr.agreement) sr.agreement->Flag(m.stamp, m.values[0] != 0.0);
    Deliver(m);
  }
}

void Session::CreateStatesUpTo(const Measurement& m) {
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    BodyRuntime& br = bodies_[b];
    if (!br.started || br.period <= 0) continue;
    // A state needs the motion data before it: create states up to this
    // measurement when it is the body's motion data, else only up to the
    // motion data seen so far (so states never outrun an IMU outage or end).
    const bool motion = br.cfg->motion && m.topic == br.cfg->motion->topic;
    const Time horizon = motion ? m.stamp : br.last_motion_stamp;
    while (br.next_stamp <= horizon) {
      const Time t = br.next_stamp;
      br.next_stamp += br.period;
      NewState(static_cast<int>(b), t);
    }
  }
}

void Session::CreateFinalStates() {
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    BodyRuntime& br = bodies_[b];
    if (!br.started || br.period <= 0) continue;
    while (br.next_stamp <= br.last_motion_stamp) {
      const Time t = br.next_stamp;
      br.next_stamp += br.period;
      NewState(static_cast<int>(b), t);
    }
  }
}

void Session::NewState(int body, Time stamp) {
  CreateState(body, stamp);
  estimator_->OnNewState(*this, stamp);
}

void Session::CreateState(int body, Time stamp) {
  BodyRuntime& br = bodies_[body];
  const auto& states = graph_.States(body);
  NavState guess = states.empty() ? InitialFirstState(body) : graph_.Get(states.back().ref);
  const bool has_previous = !states.empty();
  StateInfo previous = has_previous ? states.back() : StateInfo{};
  StateRef ref = graph_.AddState(body, stamp, guess);
  StateInfo info{ref, stamp};
  if (has_previous && br.motion) {
    current_instance_ = br.motion_instance;
    br.motion->OnNewState(previous, info, *this);
  }
  for (int f : br.followers) CreateState(f, stamp);
  for (std::size_t i = 0; i < instances_.size(); ++i) {
    if (!instances_[i].plugin) continue;
    current_instance_ = static_cast<int>(i);
    instances_[i].plugin->OnNewState(info, *this);
  }
  if (!pending_.empty()) {
    std::vector<Request> still;
    for (auto& r : pending_)
      if (!TryResolve(r, false)) still.push_back(std::move(r));
    pending_ = std::move(still);
  }
}

void Session::CountGraphPeak() {
  long states = 0;
  for (int b = 0; b < graph_.NumBodies(); ++b)
    states += static_cast<long>(graph_.States(b).size() - graph_.States(b).first());
  report_.peak_graph_states = std::max(report_.peak_graph_states, states);
  report_.peak_graph_factors =
      std::max(report_.peak_graph_factors, static_cast<long>(graph_.NumFactors() - graph_.FirstFactor()));
}

void Session::Retire(const std::vector<int>& state_end, std::size_t factor_end) {
  CountGraphPeak();
  for (int b = 0; b < graph_.NumBodies() && b < static_cast<int>(state_end.size()); ++b) {
    const StateList& st = graph_.States(b);
    const std::size_t end = std::min<std::size_t>(std::max(state_end[b], 0), initialised_.at(b));
    if (end <= st.first()) continue;
    TrajectoryRecorder& rec = archive_.Final(b, bodies_[b].cfg->name, false, HasTruth(b));
    for (std::size_t i = st.first(); i < end; ++i) rec.Add({st[i].stamp, graph_.Get(st[i].ref), std::nullopt, {}});
    graph_.RetireStates(b, end);
    TruthTrack& truth = bodies_[b].truth;
    archive_.Settle(b, truth, false);
    truth.DropBefore(std::min(graph_.States(b).front().stamp, archive_.OldestPending(b)));
  }
  graph_.RetireFactors(factor_end);
}

void Session::RecordRealtime(int body, RecordedState s) {
  const bool covariance = pipeline_.estimator.Bool("covariance");
  archive_.Realtime(body, bodies_.at(body).cfg->name, covariance, HasTruth(body)).Add(std::move(s));
  archive_.Settle(body, bodies_[body].truth, false);
}

void Session::ArchiveRemaining() {
  CountGraphPeak();
  for (int b = 0; b < graph_.NumBodies(); ++b) {
    const StateList& st = graph_.States(b);
    const bool with_sigma = b < static_cast<int>(report_.sigmas.size()) && report_.sigmas[b].size() == st.size() &&
                            st.first() == 0;
    TrajectoryRecorder& rec = archive_.Final(b, bodies_[b].cfg->name, with_sigma, HasTruth(b));
    for (const auto& s : st) {
      RecordedState r{s.stamp, graph_.Get(s.ref), std::nullopt, {}};
      if (with_sigma) r.sigma = report_.sigmas[b][s.ref.index];
      rec.Add(std::move(r));
    }
    // Fixed-lag: every body has its real-time files, empty when none of its
    // states was ever estimated as newest (a file of that name from an
    // earlier run into the folder must not stay beside these results).
    if (report_.estimator == "fixed_lag")
      archive_.Realtime(b, bodies_[b].cfg->name, pipeline_.estimator.Bool("covariance"), HasTruth(b));
    archive_.Settle(b, bodies_[b].truth, true);
  }
}

bool Session::Relinearize() {
  bool changed = false;
  for (auto& br : bodies_) {
    if (!br.motion) continue;
    current_instance_ = br.motion_instance;
    changed = br.motion->Relinearize(*this) || changed;
  }
  return changed;
}

}  // namespace kestrel
