// Session: how a factor reaches graph states (docs/pipeline.md 15.2): exact
// time through the motion model's predictor or by interpolation, or the
// nearest state; factors on states an estimator no longer accepts are counted
// as late.
#include <boost/math/distributions/chi_squared.hpp>

#include "estimation/session.hpp"

namespace kestrel {

bool Session::Accepts(const StateRef& s, InstanceStats& st) {
  // A state that left the graph was marginalised first.
  const bool here = s.index >= 0 && static_cast<std::size_t>(s.index) >= graph_.States(s.body).first();
  if (here && estimator_->Accepts(s)) return true;
  ++st.skipped["late: its state had already left the fixed-lag window (marginalised)"];
  ++report_.late_factors;
  return false;
}

std::vector<StateCost::VariableSlot> Session::VariableSlots(const StateResidual& r, const std::string& who) const {
  std::vector<StateCost::VariableSlot> out;
  const std::vector<int>& ids = r.VariableIds();
  if (!ids.empty() && !dynamic_cast<const VariableResidual*>(&r))
    throw PluginError("'" + who + "': a residual that lists variables must derive from VariableResidual");
  for (int id : ids) {
    if (id < 0 || id >= graph_.NumVariables())
      throw PluginError("'" + who + "': a residual on variable id " + std::to_string(id) + ", which does not exist (" +
                        std::to_string(graph_.NumVariables()) + " declared)");
    const GraphVariable& v = graph_.variable(id);
    out.push_back({v.ambient, v.info.kind == VariableKind::kRotation});
  }
  return out;
}

void Session::AddAt(Time stamp, const std::vector<int>& bodies,
                    std::unique_ptr<StateResidual> residual, const Measurement* m) {
  const std::string& who = stats_.at(current_instance_).name;
  if (!residual || residual->NumStates() != static_cast<int>(bodies.size()))
    throw PluginError("factor instance '" + who + "': AddAt with " + std::to_string(bodies.size()) +
                      " bodies for a residual on " +
                      (residual ? std::to_string(residual->NumStates()) : "no") + " states");
  for (int b : bodies)
    if (b < 0 || b >= graph_.NumBodies())
      throw PluginError("factor instance '" + who + "': AddAt on an unknown body id " + std::to_string(b));
  Request r{stamp, bodies, std::shared_ptr<StateResidual>(std::move(residual)), current_instance_,
            m ? m->origin : std::string()};
  if (!TryResolve(r, data_done_)) pending_.push_back(std::move(r));
}

bool Session::TryResolve(Request& r, bool final_pass) {
  InstanceStats& st = stats_.at(r.instance);
  const Instance& inst = instances_.at(r.instance);
  std::vector<StateRef> refs;
  std::vector<Time> times;
  std::vector<StateCost::Slot> slots;
  for (int b : r.bodies) {
    const BodyRuntime& br = bodies_[b];
    const auto& states = graph_.States(b);
    int idx = graph_.StateAtOrBefore(b, r.stamp);
    if (idx < 0) {
      ++st.skipped["before the first state of " + br.cfg->name];
      return true;
    }
    if (!Accepts(StateRef{b, idx}, st)) return true;
    const StateInfo& si = states[idx];
    Time period = br.period > 0 ? br.period
                 : (!br.cfg->follow.empty() ? bodies_[pipeline_.BodyIndex(br.cfg->follow)].period : 0);
    StateCost::Slot slot;
    const bool is_last = idx + 1 == static_cast<int>(states.size());
    if (si.stamp == r.stamp) {
      refs.push_back(si.ref);
    } else if (br.motion && !inst.nearest) {
      // Exact: predict the state at the measurement's time from the one before.
      if (is_last && final_pass && period > 0 && r.stamp - si.stamp > period) {
        ++st.skipped["after the last state of " + br.cfg->name];
        return true;
      }
      // Motion data must reach the measurement: not past the IMU's end, not
      // across an outage (a gap longer than a state period).
      if (r.stamp - br.last_motion_stamp > period || r.stamp - si.stamp > 2 * period) {
        ++st.skipped["no motion data at the measurement time of " + br.cfg->name];
        return true;
      }
      auto pred = br.motion->Predictor(si.stamp, r.stamp, graph_.Get(si.ref));
      if (!pred) {
        ++st.skipped["no motion data to predict " + br.cfg->name + " at the measurement time"];
        return true;
      }
      slot.predictor = std::move(pred);
      refs.push_back(si.ref);
    } else {
      if (is_last && !final_pass) return false;  // wait for the next state
      if (is_last) {
        if (period > 0 && r.stamp - si.stamp > period / 2) {
          ++st.skipped["after the last state of " + br.cfg->name];
          return true;
        }
        refs.push_back(si.ref);
      } else if (inst.nearest) {
        const StateInfo& next = states[idx + 1];
        refs.push_back(next.stamp - r.stamp < r.stamp - si.stamp ? next.ref : si.ref);
      } else {
        // Exact for a body without a motion model: interpolate its two states.
        const StateInfo& next = states[idx + 1];
        slot.bases = 2;
        slot.alpha = ToSeconds(r.stamp - si.stamp) / ToSeconds(next.stamp - si.stamp);
        refs.push_back(si.ref);
        refs.push_back(next.ref);
      }
    }
    times.push_back(slot.predictor || slot.bases == 2 ? r.stamp : states[refs.back().index].stamp);
    slots.push_back(std::move(slot));
  }
  GraphFactor f;
  f.cost = std::make_unique<StateCost>(r.residual, std::move(slots), VariableSlots(*r.residual, st.name));
  f.variables = r.residual->VariableIds();
  f.states = std::move(refs);
  f.slot_times = std::move(times);
  f.instance = r.instance;
  f.loss = inst.loss.get();
  f.stamp = r.stamp;
  f.origin = r.origin;
  if (inst.gate > 0)
    f.gate = boost::math::quantile(boost::math::chi_squared(r.residual->Dimension()), inst.gate);
  graph_.AddFactor(std::move(f));
  ++st.factors;
  return true;
}

void Session::AddOn(const std::vector<StateRef>& states, std::unique_ptr<StateResidual> residual,
                    const Measurement* m) {
  const std::string& who = stats_.at(current_instance_).name;
  if (!residual || residual->NumStates() != static_cast<int>(states.size()))
    throw PluginError("'" + who + "': AddOn with " + std::to_string(states.size()) +
                      " states for a residual on " +
                      (residual ? std::to_string(residual->NumStates()) : "no") + " states");
  std::vector<Time> times;
  for (const auto& s : states) {
    if (s.body < 0 || s.body >= graph_.NumBodies() || s.index < 0 ||
        s.index >= static_cast<int>(graph_.States(s.body).size()))
      throw PluginError("'" + who + "': AddOn on a state that does not exist");
  }
  for (const auto& s : states)
    if (!Accepts(s, stats_.at(current_instance_))) return;
  for (const auto& s : states) times.push_back(graph_.States(s.body)[s.index].stamp);
  const Instance& inst = instances_.at(current_instance_);
  GraphFactor f;
  f.variables = residual->VariableIds();
  std::vector<StateCost::VariableSlot> variable_slots = VariableSlots(*residual, who);
  f.cost = std::make_unique<StateCost>(std::shared_ptr<StateResidual>(std::move(residual)),
                                       std::vector<StateCost::Slot>(states.size()), std::move(variable_slots));
  f.states = states;
  f.slot_times = times;
  f.instance = current_instance_;
  f.loss = inst.loss.get();
  f.stamp = times.empty() ? 0 : times.back();
  f.origin = m ? m->origin : std::string();
  if (inst.gate > 0)
    f.gate = boost::math::quantile(boost::math::chi_squared(f.cost->num_residuals()), inst.gate);
  graph_.AddFactor(std::move(f));
  ++stats_[current_instance_].factors;
}

void Session::Skip(const Measurement&, const std::string& reason) {
  ++stats_.at(current_instance_).skipped[reason];
}

void Session::Warn(const std::string& message) {
  const std::string& who = stats_.at(current_instance_).name;
  report_.health->Plausibility(who, who + ": " + message);
}

std::optional<Eigen::Vector3d> Session::AngularRate(int body, Time t) const {
  if (body < 0 || body >= static_cast<int>(bodies_.size()) || !bodies_[body].motion) return std::nullopt;
  const int idx = graph_.StateAtOrBefore(body, t);
  const StateList& states = graph_.States(body);
  if (idx < static_cast<int>(states.first()) || idx >= static_cast<int>(states.size())) return std::nullopt;
  return bodies_[body].motion->AngularRate(t, graph_.Get(states[static_cast<std::size_t>(idx)].ref));
}

std::vector<double> Session::VariableValue(int id) const {
  if (id < 0 || id >= graph_.NumVariables())
    throw Error("VariableValue: no variable of id " + std::to_string(id) + " (the pipeline declares " +
                std::to_string(graph_.NumVariables()) + ")");
  const GraphVariable& v = graph_.variable(id);
  return std::vector<double>(v.value.begin(), v.value.begin() + v.ambient);
}

std::string Session::FrameIdMismatch(const std::string& frame_id, const SensorFrameConfig& sf,
                                     const std::vector<std::string>& bodies, const std::string& consumer) const {
  const std::string id = NormalizeFrameId(frame_id);
  if (!sf.name.empty()) {
    if (id == sf.name) return "";
    return "frame is '" + id + "', but " + consumer + ".sensor_frame says '" + sf.name +
           "': name the frame the topic is in (and declare frames." + id + " if it is not)";
  }
  std::string expected;
  for (const auto& b : bodies) {
    const std::string& f = pipeline_.bodies[static_cast<std::size_t>(pipeline_.BodyIndex(b))].frame;
    if (id == f) return "";
    expected += (expected.empty() ? "" : " or ") + f;
  }
  const bool declared = pipeline_.frames.frames().count(id) > 0;
  return "frame is '" + id + "', not the body frame " + expected + " that " + consumer +
         " assumes without a sensor_frame: " +
         (declared ? "add sensor_frame: " + id + " to " + consumer
                   : "the transform " + expected + " <- " + id + " is missing: declare frames." + id +
                         ": {parent: " + expected + ", rotation_rpy_deg: [...], translation: [...]} and add "
                         "sensor_frame: " + id + " to " + consumer +
                         " (or bodies.<name>.frame: " + id + " if the body frame is that sensor's)");
}

void Session::CheckFrameId(const Measurement& m, const SensorFrameConfig& sf, const std::vector<std::string>& bodies,
                           const std::string& consumer) const {
  const std::string why = FrameIdMismatch(m.frame_id, sf, bodies, consumer);
  if (!why.empty()) throw DataError(m.origin + ": the message's " + why);
}

void Session::RefreshPredictors() {
  for (auto& f : graph_.factors()) {
    if (!f.cost) continue;  // released by the fixed-lag smoother
    auto& slots = f.cost->slots();
    for (std::size_t k = 0, b = 0; k < slots.size(); b += slots[k].bases, ++k) {
      if (!slots[k].predictor) continue;
      const StateRef& s = f.states[b];
      const BodyRuntime& br = bodies_[s.body];
      auto pred = br.motion->Predictor(graph_.States(s.body)[s.index].stamp, f.slot_times[k], graph_.Get(s));
      if (pred) slots[k].predictor = std::move(pred);
    }
  }
}

}  // namespace kestrel
