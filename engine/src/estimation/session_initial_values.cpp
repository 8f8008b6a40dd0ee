// Session: initial values of new states (docs/pipeline.md 15.3) and the
// first-state priors (15.5).
#include <algorithm>
#include <cmath>
#include <optional>

#include "estimation/session.hpp"
#include "estimation/state_prior.hpp"
#include "kestrel/so3.hpp"

namespace kestrel {

NavState Session::InitialFirstState(int body) const {
  const BodyConfig& bc = *bodies_[body].cfg;
  const Params& in = bc.initial;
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
        x0 = *xt;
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
