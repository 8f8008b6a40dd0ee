// Sensor models of the UAV + UGV scenario (sensor_models.hpp). Times t are
// seconds from the start; every sample is stamped with an exact nanosecond
// stamp and evaluated at exactly that time (the IMU at the middle of its
// sample interval, the value a zero-order-hold integrator applies).
#include "sensor_models.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "kestrel/so3.hpp"

namespace kestrel::sim {
namespace {

/// An independent random stream per sensor.
struct Rng {
  Rng(unsigned seed, unsigned id) {
    std::seed_seq seq{seed, id, 0x6b657374u};
    rng.seed(seq);
  }
  double Normal(double sigma) { return sigma * n01(rng); }
  Eigen::Vector3d Normal3(double sigma) {
    const double x = Normal(sigma), y = Normal(sigma), z = Normal(sigma);
    return {x, y, z};
  }
  /// Always draws, so that p does not change the stream's other draws.
  bool Bernoulli(double p) { return u01(rng) < p; }
  double Exponential(double mean) { return -mean * std::log1p(-u01(rng)); }
  std::mt19937 rng;
  std::normal_distribution<double> n01{0.0, 1.0};
  std::uniform_real_distribution<double> u01{0.0, 1.0};
};

enum : unsigned { kImuNoise = 1, kImuBiasWalk, kOdomNoise, kLidar, kUwb, kAltimeter, kVo, kHover,
                  kImuTurnOn, kOdomDrift };

/// The sample grid of one sensor: stamps start + round(k * 1e9 / rate) ns for
/// k = 0, 1, ... while k / rate <= duration; f(stamp, t) with t the exact
/// seconds from the start of that stamp.
template <typename F>
void ForEachSample(const ScenarioSpec& sp, double rate, F f) {
  const Time t0 = FromSeconds(sp.start_time);
  const long n = static_cast<long>(std::floor(sp.duration * rate + 1e-9)) + 1;
  for (long k = 0; k < n; ++k) {
    const Time offset = static_cast<Time>(std::llround(static_cast<double>(k) * 1e9 / rate));
    f(t0 + offset, static_cast<double>(offset) * 1e-9);
  }
}

Eigen::VectorXd Vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double d : v) x(i++) = d;
  return x;
}

Eigen::VectorXd PoseVec(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  return Vec({p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()});
}

/// The UGV odometry's drift: position and heading random walks, drawn at the
/// odometry rate from zero at the start and linearly interpolated between.
class Drift {
 public:
  Drift(const ScenarioSpec& sp) : dt_(1.0 / sp.odometry.rate_hz) {
    Rng rng(sp.seed, kOdomDrift);
    const auto& o = sp.odometry;
    const double s = std::sqrt(dt_);
    Eigen::Vector4d x = Eigen::Vector4d::Zero();  // dx dy dz dyaw
    const long n = static_cast<long>(std::ceil(sp.duration / dt_)) + 2;
    for (long k = 0; k < n; ++k) {
      knots_.push_back(x);
      x += Eigen::Vector4d(rng.Normal(o.drift_rw * s), rng.Normal(o.drift_rw * s),
                           rng.Normal(o.drift_rw_z * s), rng.Normal(o.yaw_drift_rw * s));
    }
  }
  /// dx dy dz dyaw at t.
  Eigen::Vector4d At(double t) const {
    const double k = std::clamp(t / dt_, 0.0, static_cast<double>(knots_.size() - 1));
    const std::size_t i = std::min(static_cast<std::size_t>(k), knots_.size() - 2);
    const double a = k - static_cast<double>(i);
    return (1.0 - a) * knots_[i] + a * knots_[i + 1];
  }
  /// The odometry's (drifting) pose of the UGV, from the true one.
  void Apply(double t, const Eigen::Vector3d& p, const Eigen::Matrix3d& R, Eigen::Vector3d* p_o,
             Eigen::Matrix3d* R_o) const {
    const Eigen::Vector4d d = At(t);
    *p_o = p + d.head<3>();
    *R_o = so3::FromRollPitchYaw(0.0, 0.0, d(3)) * R;
  }

 private:
  double dt_;
  std::vector<Eigen::Vector4d> knots_;
};

/// Contiguous runs of `on` samples as [first stamp, last stamp + period) intervals.
class IntervalCollector {
 public:
  explicit IntervalCollector(Time period) : period_(period) {}
  void Sample(Time stamp, bool on) {
    if (on && !open_) begin_ = stamp;
    if (!on && open_) out_.push_back({begin_, last_ + period_});
    if (on) last_ = stamp;
    open_ = on;
  }
  std::vector<std::pair<Time, Time>> Finish() {
    if (open_) out_.push_back({begin_, last_ + period_});
    open_ = false;
    return out_;
  }

 private:
  Time period_, begin_ = 0, last_ = 0;
  bool open_ = false;
  std::vector<std::pair<Time, Time>> out_;
};

/// Whether start <= t < end for one of `windows` or for one of its copies
/// shifted by a whole number of periods (period 0: the windows alone).
bool Inside(const std::vector<HoverScenario::Window>& windows, double period, double t) {
  for (const auto& w : windows) {
    // The latest copy that has begun (the windows themselves when none has).
    const double n = period > 0.0 ? std::max(0.0, std::floor((t - w.start) / period)) : 0.0;
    if (t >= w.start + n * period && t < w.end + n * period) return true;
  }
  return false;
}

constexpr double kDeg = M_PI / 180.0;

SimStream NewStream(std::string name, std::string topic, StreamKind kind, std::string frame) {
  SimStream s;
  s.name = std::move(name);
  s.topic = std::move(topic);
  s.kind = kind;
  s.frame_id = std::move(frame);
  return s;
}

}  // namespace

SimData Simulate(const ScenarioSpec& sp) {
  const HoverScenario sc(sp.motion);
  const Eigen::Vector3d g(0, 0, -sp.gravity);
  const Drift drift(sp);
  SimData data;
  auto fact = [&](const std::string& name, double v) { data.facts.emplace_back(name, v); };

  // IMU: white noise, turn-on bias (fixed offset + per-seed draw), bias random walk.
  {
    const auto& im = sp.imu;
    const double dt = 1.0 / im.rate_hz;
    SimStream imu = NewStream("uav_imu", "/uav/imu", StreamKind::kImu, "uav/imu");
    imu.sigma = im.accel_noise / std::sqrt(dt);
    imu.sigma2 = im.gyro_noise / std::sqrt(dt);
    SimStream bias = NewStream("uav_truth_bias", "/uav/truth/imu_bias", StreamKind::kBias, "");
    bias.in_bag = false;
    Rng noise(sp.seed, kImuNoise), walk(sp.seed, kImuBiasWalk), turn_on(sp.seed, kImuTurnOn);
    Eigen::Vector3d ba = im.accel_bias + turn_on.Normal3(im.accel_bias_sigma);
    Eigen::Vector3d bg = im.gyro_bias + turn_on.Normal3(im.gyro_bias_sigma);
    fact("imu_accel_bias_initial_norm", ba.norm());
    fact("imu_gyro_bias_initial_norm", bg.norm());
    ForEachSample(sp, im.rate_hz, [&](Time stamp, double t) {
      const Eigen::Matrix<double, 6, 1> m = sc.UavImu(t + 0.5 * dt, g);
      const Eigen::Vector3d a = m.head<3>() + ba + noise.Normal3(imu.sigma);
      const Eigen::Vector3d w = m.tail<3>() + bg + noise.Normal3(imu.sigma2);
      imu.Add(stamp, Vec({a.x(), a.y(), a.z(), w.x(), w.y(), w.z()}));
      bias.Add(stamp, Vec({ba.x(), ba.y(), ba.z(), bg.x(), bg.y(), bg.z()}));
      ba += walk.Normal3(im.accel_bias_rw * std::sqrt(dt));
      bg += walk.Normal3(im.gyro_bias_rw * std::sqrt(dt));
    });
    data.streams.push_back(std::move(imu));
    data.streams.push_back(std::move(bias));
  }

  // Motion-capture truth of both vehicles.
  {
    SimStream uav = NewStream("uav_truth", "/uav/truth", StreamKind::kPose, "world");
    SimStream ugv = NewStream("ugv_truth", "/ugv/truth", StreamKind::kPose, "world");
    SimStream vel = NewStream("uav_truth_velocity", "/uav/truth/velocity", StreamKind::kVelocity, "world");
    ForEachSample(sp, sp.truth_rate_hz, [&](Time stamp, double t) {
      uav.Add(stamp, PoseVec(sc.UavPosition(t), Eigen::Quaterniond(sc.UavRotation(t))));
      ugv.Add(stamp, PoseVec(sc.UgvPosition(t), Eigen::Quaterniond(sc.UgvRotation(t))));
      const Eigen::Vector3d v = sc.UavVelocity(t);
      vel.Add(stamp, Vec({v.x(), v.y(), v.z()}));
    });
    data.streams.push_back(std::move(uav));
    data.streams.push_back(std::move(ugv));
    data.streams.push_back(std::move(vel));
  }

  // UGV odometry: truth + drift + white noise; twist in the body frame.
  {
    SimStream s = NewStream("ugv_odom", "/ugv/odom", StreamKind::kOdometry, "odom");
    s.child_frame_id = "ugv/base_link";
    s.sigma = sp.odometry.sigma;
    Rng rng(sp.seed, kOdomNoise);
    Eigen::Vector3d p_o;
    Eigen::Matrix3d R_o;
    ForEachSample(sp, sp.odometry.rate_hz, [&](Time stamp, double t) {
      const Eigen::Matrix3d R = sc.UgvRotation(t);
      drift.Apply(t, sc.UgvPosition(t), R, &p_o, &R_o);
      const Eigen::Vector3d p = p_o + rng.Normal3(sp.odometry.sigma);
      const Eigen::Vector3d v = R.transpose() * sc.UgvVelocity(t) + rng.Normal3(sp.odometry.twist_sigma);
      const Eigen::Quaterniond q(R_o);
      s.Add(stamp, Vec({p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w(), v.x(), v.y(), v.z(), 0.0, 0.0,
                        sc.UgvYawRate(t)}));
    });
    const Eigen::Vector4d d = drift.At(sp.duration);
    fact("odometry_drift_final_m", d.head<3>().norm());
    fact("odometry_yaw_drift_final_rad", d(3));
    data.streams.push_back(std::move(s));
  }

  // LiDAR detections of the UAV: visible inside the field of view and range
  // (or inside configured windows), detected with a probability, measured in
  // the LiDAR frame and put in the world through the UGV's drifting odometry.
  {
    const auto& li = sp.lidar;
    SimStream s = NewStream("lidar", "/ugv/lidar/uav", StreamKind::kPosition, "odom");
    s.sigma = li.sigma;
    Rng rng(sp.seed, kLidar);
    IntervalCollector visible(static_cast<Time>(std::llround(1e9 / li.rate_hz)));
    long n_visible = 0, n_scans = 0;
    Eigen::Vector3d p_o;
    Eigen::Matrix3d R_o;
    ForEachSample(sp, li.rate_hz, [&](Time stamp, double t) {
      const Eigen::Matrix3d R = sc.UgvRotation(t);
      const Eigen::Vector3d p_ugv = sc.UgvPosition(t);
      const Eigen::Vector3d mount_W = p_ugv + R * li.mount;
      const Eigen::Vector3d rel = R.transpose() * (sc.UavPosition(t) - mount_W);  // LiDAR frame
      bool in_view;
      if (li.visibility == "windows") {
        in_view = Inside(li.windows, sp.pattern_period, t);
      } else {
        const double range = rel.norm();
        const double elevation = std::atan2(rel.z(), std::hypot(rel.x(), rel.y())) / kDeg;
        const double azimuth = std::atan2(rel.y(), rel.x()) / kDeg;
        in_view = range >= li.min_range && range <= li.max_range && elevation >= li.elevation_min &&
                  elevation <= li.elevation_max && std::abs(azimuth) <= 0.5 * li.azimuth_fov;
      }
      // Every scan draws noise and detection, so visibility and the detection
      // probability do not change the noise of the detections that are kept.
      const Eigen::Vector3d measured = rel + rng.Normal3(li.sigma);
      const bool detected = rng.Bernoulli(li.detection_probability);
      ++n_scans;
      n_visible += in_view;
      visible.Sample(stamp, in_view);
      if (!in_view || !detected) return;
      drift.Apply(t, p_ugv, R, &p_o, &R_o);
      const Eigen::Vector3d p = p_o + R_o * (li.mount + measured);
      s.Add(stamp, Vec({p.x(), p.y(), p.z()}));
    });
    data.annotations.push_back({"lidar_windows", visible.Finish()});
    fact("lidar_visible_fraction", n_scans ? static_cast<double>(n_visible) / n_scans : 0.0);
    double longest = 0.0;
    Time prev = FromSeconds(sp.start_time);
    for (Time t : s.stamps) {
      longest = std::max(longest, ToSeconds(t - prev));
      prev = t;
    }
    longest = std::max(longest, sp.start_time + sp.duration - ToSeconds(prev));
    fact("lidar_longest_gap_s", longest);
    data.streams.push_back(std::move(s));
  }

  // UWB ranges antenna to antenna, with occasional non-line-of-sight ranges
  // (a positive, exponentially distributed excess path length).
  {
    const auto& u = sp.uwb;
    SimStream s = NewStream("uwb", "/uwb/range", StreamKind::kRange, "uav/uwb");
    s.sigma = u.sigma;
    s.radiation_type = 1;
    s.min_range = 0.0;
    s.max_range = 100.0;
    Rng rng(sp.seed, kUwb);
    long nlos = 0;
    ForEachSample(sp, u.rate_hz, [&](Time stamp, double t) {
      const Eigen::Vector3d a = sc.UavPosition(t) + sc.UavRotation(t) * u.uav_antenna;
      const Eigen::Vector3d b = sc.UgvPosition(t) + sc.UgvRotation(t) * u.ugv_antenna;
      double r = (a - b).norm() + rng.Normal(u.sigma);
      const bool is_nlos = rng.Bernoulli(u.nlos_probability);
      const double excess = rng.Exponential(u.nlos_bias_mean);
      if (is_nlos) {
        r += excess;
        ++nlos;
      }
      s.Add(stamp, Vec({static_cast<float>(r)}));  // sensor_msgs/Range is float32
    });
    fact("uwb_nlos_ranges", static_cast<double>(nlos));
    data.streams.push_back(std::move(s));
  }

  // Altimeter: height above the flat floor z = 0.
  {
    SimStream s = NewStream("altimeter", "/uav/altimeter", StreamKind::kRange, "uav/altimeter");
    s.sigma = sp.altimeter.sigma;
    s.radiation_type = 1;
    s.field_of_view = 0.04;
    s.min_range = 0.0;
    s.max_range = 12.0;
    Rng rng(sp.seed, kAltimeter);
    ForEachSample(sp, sp.altimeter.rate_hz, [&](Time stamp, double t) {
      const float h = static_cast<float>(sc.UavPosition(t).z() + rng.Normal(sp.altimeter.sigma));
      s.Add(stamp, Vec({h}));  // sensor_msgs/Range is float32
    });
    data.streams.push_back(std::move(s));
  }

  // Visual-odometry velocity in the body frame.
  {
    SimStream s = NewStream("vo_velocity", "/uav/vo/velocity", StreamKind::kVelocity, "uav/base_link");
    s.sigma = sp.vo.sigma;
    Rng rng(sp.seed, kVo);
    ForEachSample(sp, sp.vo.rate_hz, [&](Time stamp, double t) {
      const Eigen::Vector3d v = sc.UavRotation(t).transpose() * sc.UavVelocity(t) + rng.Normal3(sp.vo.sigma);
      s.Add(stamp, Vec({v.x(), v.y(), v.z()}));
    });
    data.streams.push_back(std::move(s));
  }

  // The autopilot's hover report: late by `latency`, each report wrong with `false_rate`.
  {
    const auto& h = sp.hover_flag;
    SimStream s = NewStream("hover", "/uav/autopilot/hover", StreamKind::kFlag, "");
    Rng rng(sp.seed, kHover);
    long on_count = 0, wrong = 0;
    ForEachSample(sp, h.rate_hz, [&](Time stamp, double t) {
      bool on = sc.InHover(t - h.latency);
      if (rng.Bernoulli(h.false_rate)) on = !on;
      on_count += on;
      wrong += on != sc.InHover(t);
      s.Add(stamp, Vec({on ? 1.0 : 0.0}));
    });
    fact("hover_reports_on", static_cast<double>(on_count));
    fact("hover_reports_wrong", static_cast<double>(wrong));
    data.streams.push_back(std::move(s));
  }

  SimIntervals hover{"hover_windows", {}};
  const Time t0 = FromSeconds(sp.start_time);
  for (const auto& w : sc.HoverWindowsUntil(sp.duration))
    hover.intervals.push_back({t0 + FromSeconds(w.start), t0 + FromSeconds(w.end)});
  data.annotations.push_back(std::move(hover));
  return data;
}

}  // namespace kestrel::sim
