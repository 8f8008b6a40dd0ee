// Session: initial values of new states (docs/pipeline.md 15.3) and the
// first-state priors (15.5).
#include <algorithm>
#include <cmath>
#include <optional>
#include <map>
#include <sstream>

#include "estimation/session.hpp"
#include "estimation/state_prior.hpp"
#include "kestrel/so3.hpp"

namespace kestrel {

std::optional<Measurement> Session::NextMeasurement() {
  if (!preread_.empty()) {
    Measurement m = std::move(preread_.front());
    preread_.pop_front();
    return m;
  }
  return source_->Next();
}

void Session::PreRead() {
  // initial.from: truth: where the truth starts, so that states start where it covers the motion
  // data (read ahead at most 60 s of data for it).
  {
    std::vector<int> need;
    std::map<int, std::string> source_of;  // a derived truth stream: the source topic at its chain's start
    for (std::size_t b = 0; b < bodies_.size(); ++b)
      if (bodies_[b].cfg->initial.String("from") == "truth" && !bodies_[b].cfg->truth_topic.empty()) {
        need.push_back(static_cast<int>(b));
        std::string topic = bodies_[b].cfg->truth_topic;
        for (bool found = true; found;) {
          found = false;
          for (const auto& sc : pipeline_.streams)
            if (sc.name == topic) {
              topic = sc.input;
              found = true;
            }
        }
        source_of[static_cast<int>(b)] = topic;
      }
    std::optional<Time> t0;
    std::size_t scanned = 0;
    while (!need.empty()) {
      for (; scanned < preread_.size() && !need.empty(); ++scanned) {
        const Measurement& m = preread_[scanned];
        for (auto it = need.begin(); it != need.end();)
          if (m.topic == source_of[*it]) {
            bodies_[*it].truth_first = m.stamp;
            it = need.erase(it);
          } else {
            ++it;
          }
      }
      if (need.empty()) break;
      if (!preread_.empty() && preread_.back().stamp - preread_.front().stamp > FromSeconds(60.0)) break;
      std::optional<Measurement> m = source_->Next();
      if (!m) break;
      if (!t0) t0 = m->stamp;
      preread_.push_back(std::move(*m));
    }
  }
  // initial.attitude_from: the first orientation of that topic, through its frame id's transform.
  auto attitude_of = [&](const Measurement& m, const BodyConfig& bc) -> std::optional<Eigen::Quaterniond> {
    const Eigen::VectorXd v = m.values.segment<4>(m.type == "pose" ? 3 : 0);
    if (v.norm() < 0.5) return std::nullopt;  // an orientation of zero means "not given"
    Eigen::Quaterniond q_WS(v(3), v(0), v(1), v(2));
    q_WS.normalize();
    Eigen::Quaterniond q_BS = Eigen::Quaterniond::Identity();
    if (!m.frame_id.empty() && NormalizeFrameId(m.frame_id) != bc.frame) {
      std::string why;
      if (auto sf = pipeline_.frames.Resolve(m.frame_id, {bc.frame}, &why)) q_BS = sf->q_BS;
      else throw DataError(m.origin + ": bodies." + bc.name + ".initial: " + why);
    }
    return Eigen::Quaterniond(q_WS * q_BS.conjugate());
  };
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const BodyConfig& bc = *bodies_[b].cfg;
    if (!bc.initial.Has("attitude_from")) continue;
    const std::string topic = bc.initial.String("attitude_from");
    std::size_t k = 0;
    while (!bodies_[b].attitude_start) {
      if (k == preread_.size()) {
        if (!preread_.empty() && preread_.back().stamp - preread_.front().stamp > FromSeconds(60.0)) break;
        std::optional<Measurement> m = source_->Next();
        if (!m) break;
        preread_.push_back(std::move(*m));
      }
      const Measurement& m = preread_[k++];
      if (m.topic == topic && (m.type == "orientation" || m.type == "pose")) bodies_[b].attitude_start = attitude_of(m, bc);
    }
    if (!bodies_[b].attitude_start)
      throw DataError("bodies." + bc.name + ".initial.attitude_from: no orientation on '" + topic +
                      "' in the first 60 s of data");
  }
  struct Start {
    int body = -1;
    std::string imu_topic, yaw_topic, position_topic;
    std::optional<Time> first;
    Time until = 0;
    long n = 0;
    Eigen::Vector3d sum_f = Eigen::Vector3d::Zero(), sum_w = Eigen::Vector3d::Zero();
    double sum_f2 = 0, sum_w2 = 0;
    std::optional<Eigen::Quaterniond> q_WB;  ///< from yaw_from
    std::optional<Eigen::Vector3d> p_W;      ///< from position_from
    bool Done() const {
      return first && n > 0 && (yaw_topic.empty() || q_WB) && (position_topic.empty() || p_W);
    }
    bool imu_done = false;
  };
  std::vector<Start> starts;
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const BodyConfig& bc = *bodies_[b].cfg;
    if (bc.initial.String("from") != "sensors" || !bc.motion) continue;
    Start s;
    s.body = static_cast<int>(b);
    s.imu_topic = bc.motion->topic;
    if (bc.initial.Has("yaw_from")) s.yaw_topic = bc.initial.String("yaw_from");
    if (bc.initial.Has("position_from")) s.position_topic = bc.initial.String("position_from");
    starts.push_back(s);
  }
  if (starts.empty()) return;
  const Time still = [&] {
    Time t = 0;
    for (const auto& s : starts) t = std::max(t, FromSeconds(bodies_[s.body].cfg->initial.Double("still_s")));
    return t;
  }();
  auto all_done = [&] {
    for (const auto& s : starts)
      if (!s.imu_done || !s.Done()) return false;
    return true;
  };
  // Read ahead until every such body has its still span, its yaw and its
  // position, or 10 x the span has passed (a topic that says nothing).
  std::optional<Time> t0;
  std::size_t next = 0;  // measurements already read ahead are looked at first
  while (!all_done()) {
    std::optional<Measurement> m;
    if (next < preread_.size()) m = preread_[next];
    else m = source_->Next();
    if (!m) break;
    const bool fresh = next >= preread_.size();
    if (!t0) t0 = m->stamp;
    for (auto& s : starts) {
      const BodyConfig& bc = *bodies_[s.body].cfg;
      if (m->topic == s.imu_topic && m->type == "imu" && m->values.size() == 6 && !s.imu_done) {
        if (!s.first) {
          s.first = m->stamp;
          s.until = m->stamp + FromSeconds(bc.initial.Double("still_s"));
        }
        if (m->stamp > s.until) {
          s.imu_done = true;
        } else {
          Eigen::Vector3d f = m->values.head<3>(), w = m->values.tail<3>();
          if (const auto& sf = bc.motion->sensor_frame.resolved) f = sf->R_BS() * f, w = sf->R_BS() * w;
          s.sum_f += f;
          s.sum_w += w;
          s.sum_f2 += f.squaredNorm();
          s.sum_w2 += w.squaredNorm();
          ++s.n;
        }
      }
      if (m->topic == s.yaw_topic && !s.q_WB && (m->type == "orientation" || m->type == "pose"))
        s.q_WB = attitude_of(*m, bc);
      if (m->topic == s.position_topic && !s.p_W && (m->type == "position" || m->type == "pose"))
        s.p_W = m->values.head<3>();
    }
    if (fresh) preread_.push_back(std::move(*m));
    ++next;
    if (t0 && preread_.back().stamp - *t0 > 10 * still + FromSeconds(10.0)) break;
  }
  for (auto& s : starts) {
    BodyRuntime& br = bodies_[s.body];
    const BodyConfig& bc = *br.cfg;
    const std::string key = "bodies." + bc.name + ".initial";
    if (s.n == 0)
      throw DataError(key + ".from: sensors: no IMU data on '" + s.imu_topic + "' to start from");
    if (!s.yaw_topic.empty() && !s.q_WB)
      throw DataError(key + ".yaw_from: no orientation on '" + s.yaw_topic + "' in the data read ahead (" +
                      std::to_string(preread_.size()) + " measurements)");
    if (!s.position_topic.empty() && !s.p_W)
      throw DataError(key + ".position_from: no position on '" + s.position_topic + "' in the data read ahead (" +
                      std::to_string(preread_.size()) + " measurements)");
    const double n = static_cast<double>(s.n);
    const Eigen::Vector3d f = s.sum_f / n, w = s.sum_w / n;
    const double f_sd = std::sqrt(std::max(0.0, s.sum_f2 / n - f.squaredNorm()));
    const double w_sd = std::sqrt(std::max(0.0, s.sum_w2 / n - w.squaredNorm()));
    // The specific force at rest points up: R_WB^T e_up = f / |f| (e_up = +z in enu, -z in ned).
    Eigen::Vector3d u = f.normalized();
    if (pipeline_.frame == "ned") u = -u;
    const double roll = std::atan2(u.y(), u.z());
    const double pitch = std::atan2(-u.x(), std::hypot(u.y(), u.z()));
    const Eigen::Vector3d rpy_values = bc.initial.Vector3("attitude_rpy_deg") * M_PI / 180.0;
    const double yaw = s.q_WB ? so3::RollPitchYaw(s.q_WB->toRotationMatrix()).z() : rpy_values.z();
    NavState x;
    x.q_WB = br.attitude_start ? *br.attitude_start : Eigen::Quaterniond(so3::FromRollPitchYaw(roll, pitch, yaw));
    x.p_W = s.p_W ? *s.p_W : bc.initial.Vector3("position");
    x.v_W.setZero();
    x.ba = bc.initial.Vector3("accel_bias");
    x.bg = w;
    br.sensor_start = x;
    std::ostringstream os;
    os.precision(4);
    os << "from sensors: " << s.n << " IMU samples from " << FormatSeconds(*s.first) << " s over "
       << bc.initial.Double("still_s") << " s: roll " << roll * 180 / M_PI << ", pitch " << pitch * 180 / M_PI
       << ", yaw " << yaw * 180 / M_PI << " deg (" << (s.q_WB ? "from " + s.yaw_topic : std::string("configured"))
       << ")" << (br.attitude_start ? "; attitude taken from " + bc.initial.String("attitude_from") + " instead" : "")
       << "; gyro bias (" << w.x() << ", " << w.y() << ", " << w.z() << ") rad/s; |f| " << f.norm()
       << " m/s^2 (sd " << f_sd << "), rate sd " << w_sd << " rad/s; position "
       << (s.p_W ? "from " + s.position_topic : std::string("configured"));
    report_.initial_notes[bc.name] = os.str();
    // Not still: the levelling and the gyro bias are wrong. Say so.
    if (f_sd > 0.5 || w_sd > 0.05 || w.norm() > 0.2) {
      std::ostringstream warn;
      warn.precision(3);
      warn << key << ".from: sensors: the first " << bc.initial.Double("still_s")
           << " s of '" << s.imu_topic << "' do not look still (specific force sd " << f_sd
           << " m/s^2, rate sd " << w_sd << " rad/s, mean rate " << w.norm()
           << " rad/s; expected below 0.5, 0.05 and 0.2): roll, pitch and the gyro bias taken from them are wrong; "
              "start at a still period or shorten still_s";
      report_.health->Plausibility(key, warn.str());
    }
  }
}

NavState Session::InitialFirstState(int body) const {
  const BodyConfig& bc = *bodies_[body].cfg;
  const Params& in = bc.initial;
  if (in.String("from") == "sensors" && bodies_[body].sensor_start) return *bodies_[body].sensor_start;
  NavState x;
  x.ba = in.Vector3("accel_bias");
  x.bg = in.Vector3("gyro_bias");
  if (in.String("from") == "values") {
    Eigen::Vector3d rpy = in.Vector3("attitude_rpy_deg") * M_PI / 180.0;
    x.q_WB = Eigen::Quaterniond(so3::FromRollPitchYaw(rpy[0], rpy[1], rpy[2]));
    x.p_W = in.Vector3("position");
    x.v_W = in.Vector3("velocity");
  }
  return x;
}

void Session::InitialiseNewStates() {
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const BodyRuntime& br = bodies_[b];
    const auto& states = graph_.States(static_cast<int>(b));
    std::size_t& done = initialised_.at(b);
    if (done >= states.size()) continue;
    const Params& in = br.cfg->initial;
    const bool from_truth = in.String("from") == "truth";
    const bool guess_truth = in.String("guess") == "truth";
    auto truth_at = [&](Time t) -> std::optional<NavState> {
      auto x = br.truth.At(t);
      if (x) {
        x->ba = in.Vector3("accel_bias");
        x->bg = in.Vector3("gyro_bias");
      }
      return x;
    };
    if (done == 0) {
      NavState x0 = InitialFirstState(static_cast<int>(b));
      if (from_truth) {
        auto xt = truth_at(states[0].stamp);
        if (!xt && !data_done_ && (br.truth.empty() || br.truth.last() < states[0].stamp))
          continue;  // the truth at the first state has not been read yet
        if (!xt)
          throw DataError("bodies." + br.cfg->name + ".initial.from: truth: the truth topic '" +
                          br.cfg->truth_topic + "' has no pose at the first state time " +
                          FormatSeconds(states[0].stamp) + " s" +
                          (br.truth.empty() ? " (no truth at all)"
                                            : " (truth covers " + FormatSeconds(br.truth.first()) + " to " +
                                                  FormatSeconds(br.truth.last()) + " s)"));
        const Eigen::Quaterniond q_values = x0.q_WB;
        x0 = *xt;
        if (!br.truth.has_attitude()) x0.q_WB = q_values;  // a position-only truth: attitude from initial.*
        if (br.attitude_start) x0.q_WB = *br.attitude_start;
        if (br.cfg->position_only) x0.q_WB.setIdentity(), x0.v_W.setZero();
      }
      graph_.Set(states[0].ref, x0);
      bodies_[b].initial_value = x0;  // the first-state prior is centred here
      done = 1;
      AddFirstStatePrior(static_cast<int>(b));
    }
    for (std::size_t k = done; k < states.size(); ++k) {
      NavState prev = graph_.Get(states[k - 1].ref);
      std::optional<NavState> guess;
      if (guess_truth) {
        guess = truth_at(states[k].stamp);
        if (guess && !br.truth.has_attitude()) guess->q_WB = prev.q_WB;  // position-only truth
        if (guess && br.cfg->position_only) guess->q_WB.setIdentity(), guess->v_W.setZero();
      }
      if (!guess && br.motion) {
        auto pred = br.motion->Predictor(states[k - 1].stamp, states[k].stamp, prev);
        NavState x;
        if (pred && pred->Predict(prev, &x, nullptr)) guess = x;
      }
      graph_.Set(states[k].ref, guess ? *guess : prev);
    }
    done = states.size();
  }
}

void Session::InitialiseFromFirstStates() {
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    std::size_t& done = initialised_[b];
    done = std::min<std::size_t>(done, 1);
    const auto& states = graph_.States(static_cast<int>(b));
    if (done == 1 && !states.empty()) graph_.Set(states[0].ref, bodies_[b].initial_value);
  }
  InitialiseNewStates();
}

void Session::AddFirstStatePrior(int b) {
  const BodyConfig& bc = *bodies_[b].cfg;
  const auto& states = graph_.States(b);
  const Params& pr = bc.prior;
  NavState::Tangent sig;
  sig.segment<3>(NavState::kPhi) = pr.Vector3("attitude_deg") * M_PI / 180.0;
  sig.segment<3>(NavState::kP) = pr.Vector3("position");
  sig.segment<3>(NavState::kV) = pr.Vector3("velocity");
  sig.segment<3>(NavState::kBa) = pr.Vector3("accel_bias");
  sig.segment<3>(NavState::kBg) = pr.Vector3("gyro_bias");
  if (bc.position_only) {
    NavState::Tangent only_p = NavState::Tangent::Zero();
    only_p.segment<3>(NavState::kP) = sig.segment<3>(NavState::kP);
    sig = only_p;
  }
  if ((sig.array() > 0).count() == 0) return;
  const int saved = current_instance_;
  current_instance_ = static_cast<int>(stats_.size());
  stats_.push_back({bc.name + ".prior", "(engine)", "prior"});
  instances_.push_back({});
  AddOn({states[0].ref}, std::make_unique<StatePrior>(bodies_[b].initial_value, sig), nullptr);
  current_instance_ = saved;
}

}  // namespace kestrel
