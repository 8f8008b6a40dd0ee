#include "imu_motion_model.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>

#include "imu_factor.hpp"
#include "imu_mounting.hpp"
#include "kestrel/error.hpp"

namespace kestrel::imu {
namespace {

double DoubleOr(const Params& p, const std::string& name, double fallback) {
  return p.Has(name) ? p.Double(name) : fallback;
}

double Positive(const Params& p, const std::string& name, double fallback) {
  const double v = DoubleOr(p, name, fallback);
  if (!(std::isfinite(v) && v > 0.0)) p.Fail(name, "must be a finite number > 0");
  return v;
}

std::string Describe(const ImuMotionOptions& o) {
  std::string s = "IMU motion model";
  if (!o.body.empty()) s += " of body '" + o.body + "'";
  if (!o.topic.empty()) s += " (topic '" + o.topic + "')";
  return s;
}

}  // namespace

ImuMotionOptions OptionsFromParams(const Params& params) {
  ImuMotionOptions o;
  if (params.Has("noise")) {
    const Params& n = params.Struct("noise");
    o.noise.accel_noise_density = Positive(n, "accel", o.noise.accel_noise_density);
    o.noise.gyro_noise_density = Positive(n, "gyro", o.noise.gyro_noise_density);
    o.noise.accel_bias_rw = Positive(n, "accel_bias_rw", o.noise.accel_bias_rw);
    o.noise.gyro_bias_rw = Positive(n, "gyro_bias_rw", o.noise.gyro_bias_rw);
  }
  if (params.Has("gravity")) {
    o.noise.gravity_W = params.Vector3("gravity");
    if (!o.noise.gravity_W.allFinite()) params.Fail("gravity", "must be finite");
  }
  if (params.Has("relinearize")) {
    const Params& r = params.Struct("relinearize");
    o.relinearize_accel_bias = Positive(r, "accel_bias", o.relinearize_accel_bias);
    o.relinearize_gyro_bias = Positive(r, "gyro_bias", o.relinearize_gyro_bias);
  }
  return o;
}

ImuMotionModel::ImuMotionModel(const MotionSetup& setup)
    : ImuMotionModel([&] {
        ImuMotionOptions o = OptionsFromParams(setup.params);
        o.body = setup.body;
        o.topic = setup.topic;
        o.sensor_frame = setup.sensor_frame;
        if (setup.params.Has("mounting")) o.mounting = setup.Variable("mounting", VariableKind::kRotation).id;
        return o;
      }()) {}

ImuMotionModel::ImuMotionModel(ImuMotionOptions options)
    : options_(std::move(options)), plausibility_(FromSeconds(2.0), options_.noise.gravity_W.norm()) {
  std::string error;
  if (!options_.noise.IsValid(&error)) throw Error(Describe(options_) + ": noise: " + error);
}

void ImuMotionModel::OnMeasurement(const Measurement& m) {
  const std::string where = (m.origin.empty() ? std::string("<unknown origin>") : m.origin) + ": " +
                            Describe(options_) + ": ";
  if (m.type != "imu")
    throw DataError(where + "expected a measurement of type 'imu', got '" + m.type + "'");
  if (m.values.size() != 6)
    throw DataError(where + "an imu measurement has 6 values (ax ay az wx wy wz), got " +
                    std::to_string(m.values.size()));
  static const char* const kFields[] = {"ax", "ay", "az", "wx", "wy", "wz"};
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(m.values(i))) {
      std::ostringstream os;
      os << where << "field " << kFields[i] << " is not finite (" << m.values(i) << ")";
      throw DataError(os.str());
    }
  }
  if (!samples_.empty() && m.stamp <= samples_.back().stamp)
    throw DataError(where + "IMU stamp " + FormatSeconds(m.stamp) +
                    " s is not after the previous sample's " +
                    FormatSeconds(samples_.back().stamp) + " s (stamps must increase strictly)");
  ImuSample s;
  s.stamp = m.stamp;
  s.a_m = m.values.head<3>();
  s.w_m = m.values.tail<3>();
  if (options_.sensor_frame) {
    // To the body origin: rotate, and remove the centripetal acceleration of
    // the lever arm (the angular-acceleration term is neglected: docs/math.md 9.2).
    const Eigen::Matrix3d R = options_.sensor_frame->R_BS();
    s.w_m = R * s.w_m;
    s.a_m = R * s.a_m - s.w_m.cross(s.w_m.cross(options_.sensor_frame->t_BS));
  }
  samples_.push_back(s);
  plausibility_.Add(s.stamp, s.a_m, s.w_m);
}

std::optional<Eigen::Vector3d> ImuMotionModel::AngularRate(Time t, const NavState& x) const {
  if (samples_.empty() || t < samples_.front().stamp || t > samples_.back().stamp) return std::nullopt;
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t,
                             [](Time v, const ImuSample& s) { return v < s.stamp; });
  return Eigen::Vector3d(q_BS_ * ((it - 1)->w_m - x.bg));
}

void ImuMotionModel::OnNewState(const StateInfo& a, const StateInfo& b, FactorContext& ctx) {
  if (b.stamp <= a.stamp)
    throw Error(Describe(options_) + ": OnNewState called with state times " +
                FormatSeconds(a.stamp) + " s and " + FormatSeconds(b.stamp) +
                " s, which do not increase");
  const bool any_before_b = !samples_.empty() && samples_.front().stamp < b.stamp;
  if (!any_before_b)
    throw DataError(Describe(options_) + ": no IMU sample before " + FormatSeconds(b.stamp) +
                    " s, so the states at " + FormatSeconds(a.stamp) + " s and " +
                    FormatSeconds(b.stamp) +
                    " s cannot be connected (does the IMU data start after the body's states?)");

  if (!plausibility_reported_ && plausibility_.Ready()) {
    plausibility_reported_ = true;
    // One warning with every doubt: the run's health merges findings of one check and subject.
    std::string doubts;
    for (const auto& doubt : plausibility_.Findings()) doubts += (doubts.empty() ? "" : "; and ") + doubt;
    if (!doubts.empty()) ctx.Warn("topic " + options_.topic + ": " + doubts);
  }
  if (!mounting_read_) UpdateMounting(ctx, 0.0);
  const NavState x_a = ctx.Estimate(a.ref);
  auto pim = std::make_shared<Preintegration>(options_.noise, x_a.ba, x_a.bg);
  IntegrateSamples(samples_, a.stamp, b.stamp, pim.get(), BeforeFirstSample::kHoldFirst);

  const double dt = ToSeconds(b.stamp - a.stamp);
  if (options_.mounting >= 0)
    ctx.AddOn({a.ref, b.ref}, std::make_unique<MountedImuFactor>(pim, options_.mounting), nullptr);
  else
    ctx.AddOn({a.ref, b.ref}, std::make_unique<ImuFactor>(pim), nullptr);
  ctx.AddOn({a.ref, b.ref},
            std::make_unique<BiasRandomWalkFactor>(dt, options_.noise.accel_bias_rw,
                                                   options_.noise.gyro_bias_rw),
            nullptr);
  intervals_.push_back({a.ref, b.ref, a.stamp, b.stamp, std::move(pim)});
  if (!have_state_ || b.stamp > newest_state_stamp_) newest_state_stamp_ = b.stamp;
  have_state_ = true;
  Prune();
}

std::unique_ptr<StatePredictor> ImuMotionModel::Predictor(Time t_a, Time t,
                                                          const NavState& x_a_bar) const {
  if (t < t_a) return nullptr;
  Preintegration pim(options_.noise, x_a_bar.ba, x_a_bar.bg);
  if (!IntegrateSamples(samples_, t_a, t, &pim, BeforeFirstSample::kFail)) return nullptr;
  if (options_.mounting >= 0) return std::make_unique<MountedPredictor>(std::move(pim), q_BS_);
  return std::make_unique<PreintegrationPredictor>(std::move(pim));
}

bool ImuMotionModel::UpdateMounting(const FactorContext& ctx, double threshold) {
  if (options_.mounting < 0) return false;
  const std::vector<double> v = ctx.VariableValue(options_.mounting);
  const Eigen::Quaterniond q = Eigen::Quaterniond(v.at(3), v.at(0), v.at(1), v.at(2)).normalized();
  if (mounting_read_ && q.angularDistance(q_BS_) <= threshold) return false;
  mounting_read_ = true;
  q_BS_ = q;
  return true;
}

bool ImuMotionModel::Relinearize(const FactorContext& ctx) {
  Prune();
  // A mounting that moved: the predictions (exact-time factors) were made
  // with the old one; the engine refreshes them and solves again.
  bool changed = UpdateMounting(ctx, options_.relinearize_mounting);
  for (Interval& in : intervals_) {
    NavState x_a;
    try {
      x_a = ctx.Estimate(in.a);
    } catch (const std::exception&) {
      continue;  // the state is no longer in the graph; nothing to re-linearise
    }
    const bool moved = (x_a.ba - in.pim->ba_bar()).norm() > options_.relinearize_accel_bias ||
                       (x_a.bg - in.pim->bg_bar()).norm() > options_.relinearize_gyro_bias;
    if (!moved) continue;
    Preintegration fresh(options_.noise, x_a.ba, x_a.bg);
    IntegrateSamples(samples_, in.t_a, in.t_b, &fresh, BeforeFirstSample::kHoldFirst);
    *in.pim = std::move(fresh);  // in place: the ImuFactor sees the new one
    ++num_repreintegrations_;
    changed = true;
  }
  return changed;
}

void ImuMotionModel::Prune() {
  const std::size_t before = intervals_.size();
  auto released = [](const Interval& in) { return in.pim.use_count() <= 1; };
  // The engine releases the oldest intervals first (the fixed-lag window
  // moves on): those leave from the front at every state. The rest is looked
  // through only when the list has doubled since the last look, so a run
  // whose factors all live (batch) pays O(1) per state, not O(intervals):
  // at 15,000 s (150,000 intervals) the full look at every state cost
  // minutes.
  while (!intervals_.empty() && released(intervals_.front())) intervals_.pop_front();
  if (intervals_.size() >= 2 * scanned_size_) {
    intervals_.erase(std::remove_if(intervals_.begin(), intervals_.end(), released), intervals_.end());
    scanned_size_ = std::max<std::size_t>(intervals_.size(), 64);
  }
  if (intervals_.size() == before || samples_.empty()) return;
  // Oldest time any live factor or any future prediction (from a state that
  // still exists: at least the newest) can start from.
  Time keep_from = newest_state_stamp_;
  for (const Interval& in : intervals_) keep_from = std::min(keep_from, in.t_a);
  // Keep the sample active at keep_from (the last with stamp <= keep_from).
  auto it = std::upper_bound(samples_.begin(), samples_.end(), keep_from,
                             [](Time t, const ImuSample& s) { return t < s.stamp; });
  if (it != samples_.begin()) --it;
  samples_.erase(samples_.begin(), it);
}

}  // namespace kestrel::imu
