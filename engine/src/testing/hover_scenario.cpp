// A UAV following a UGV with hover segments (kestrel/testing/hover_scenario.hpp).
//
// Time warp. With the quintic smoothstep S(x) = 6x^5 - 15x^4 + 10x^3 on [0, 1]
// (S(0) = 0, S(1) = 1, S' and S'' zero at both ends, so the bump is C2),
//   S'(x)  = 30 x^2 (1-x)^2,   S''(x) = 60 x (1-x) (1-2x),
//   P(x)   = int_0^x S = x^6 - 3x^5 + 2.5x^4,   P(1) = 1/2,
// window k = [a, b] with ramp r has the bump
//   B(t) = S((t-a+r)/r) on [a-r, a),  1 on [a, b],  1 - S((t-b)/r) on (b, b+r),
// and its running integral I(t) = int_{-inf}^t B:
//   r P(x), x = (t-a+r)/r            on the rising ramp,
//   r/2 + (t - a)                    on the plateau,
//   r/2 + (b - a) + r (x - P(x)),  x = (t-b)/r   on the falling ramp,
//   (b - a) + r                      after it.
// s(t) = t - sum_k (I_k(t) - I_k(0)), s' = 1 - sum_k B_k, s'' = -sum_k B_k'.
#include "kestrel/testing/hover_scenario.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "kestrel/so3.hpp"

namespace kestrel::testing {
namespace {

double Smoothstep(double x, int derivative) {
  switch (derivative) {
    case 0:
      return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
    case 1:
      return 30.0 * x * x * (1.0 - x) * (1.0 - x);
    default:
      return 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x);
  }
}

/// int_0^x Smoothstep.
double SmoothstepIntegral(double x) {
  const double x2 = x * x;
  return x2 * x2 * (2.5 + x * (-3.0 + x));
}

/// The bump of window w (ramp r): derivative -1 is its running integral from
/// -infinity, 0 the bump, 1 and 2 its time derivatives.
double Bump(const HoverScenario::Window& w, double r, double t, int derivative) {
  const double a = w.start, b = w.end;
  if (t < a - r) return 0.0;
  if (t < a) {  // rising ramp
    const double x = (t - (a - r)) / r;
    switch (derivative) {
      case -1:
        return r * SmoothstepIntegral(x);
      case 0:
        return Smoothstep(x, 0);
      case 1:
        return Smoothstep(x, 1) / r;
      default:
        return Smoothstep(x, 2) / (r * r);
    }
  }
  if (t <= b) {  // plateau
    switch (derivative) {
      case -1:
        return 0.5 * r + (t - a);
      case 0:
        return 1.0;
      default:
        return 0.0;
    }
  }
  if (t < b + r) {  // falling ramp
    const double x = (t - b) / r;
    switch (derivative) {
      case -1:
        return 0.5 * r + (b - a) + r * (x - SmoothstepIntegral(x));
      case 0:
        return 1.0 - Smoothstep(x, 0);
      case 1:
        return -Smoothstep(x, 1) / r;
      default:
        return -Smoothstep(x, 2) / (r * r);
    }
  }
  return derivative == -1 ? (b - a) + r : 0.0;
}

double Sinusoids(const std::vector<HoverScenario::Jitter>& terms, double scale, double t,
                 int derivative) {
  double sum = 0.0;
  for (const auto& j : terms) {
    const double w = 2.0 * M_PI * j.f, ph = w * t + j.phase;
    switch (derivative) {
      case 0:
        sum += j.amplitude * std::sin(ph);
        break;
      case 1:
        sum += j.amplitude * w * std::cos(ph);
        break;
      default:
        sum -= j.amplitude * w * w * std::sin(ph);
    }
  }
  return scale * sum;
}

}  // namespace

std::vector<HoverScenario::Window> HoverScenario::DefaultHoverWindows() {
  return {{22.0, 29.0}, {58.0, 64.0}, {95.0, 103.0}, {128.0, 135.0}};
}

// Jitter: a few cm at 0.3-0.7 Hz; hover speed RMS ~0.038 m/s, max ~0.065 m/s.
std::vector<HoverScenario::Jitter> HoverScenario::DefaultJitterX() {
  return {{0.015, 0.31, 0.0}, {0.005, 0.67, 1.1}};
}
std::vector<HoverScenario::Jitter> HoverScenario::DefaultJitterY() {
  return {{0.012, 0.43, 0.7}, {0.005, 0.59, 2.3}};
}
std::vector<HoverScenario::Jitter> HoverScenario::DefaultJitterZ() {
  return {{0.006, 0.37, 1.9}, {0.003, 0.53, 0.4}};
}

// SmoothScenario::Axis{offset, a1, f1 (Hz), ph1, a2, f2 (Hz), ph2, rate}.
SmoothScenario::Axis HoverScenario::DefaultRoll() {
  return {0.0, 0.06, 0.13, 0.0, 0.03, 0.41, 0.4, 0.0};
}
SmoothScenario::Axis HoverScenario::DefaultPitch() {
  return {0.0, 0.05, 0.11, 1.0, 0.035, 0.37, 2.0, 0.0};
}
SmoothScenario::Axis HoverScenario::DefaultYaw() {
  return {0.3, 0.8, 0.011, 0.5, 0.1, 0.047, 0.0, 0.0};
}

HoverScenario::HoverScenario() : HoverScenario(Config{}) {}

HoverScenario::HoverScenario(Config config)
    : config_(std::move(config)), angles_({}, {}, {}, config_.roll, config_.pitch, config_.yaw) {
  if (!(config_.ramp > 0.0)) throw std::invalid_argument("HoverScenario: ramp must be positive");
  if (!(config_.ugv_period > 0.0))
    throw std::invalid_argument("HoverScenario: ugv_period must be positive");
  const auto& h = config_.hover;
  for (std::size_t k = 0; k < h.size(); ++k) {
    if (!(h[k].end > h[k].start))
      throw std::invalid_argument("HoverScenario: hover window " + std::to_string(k) +
                                  " must have end > start");
    if (k > 0 && h[k - 1].end + config_.ramp > h[k].start - config_.ramp)
      throw std::invalid_argument("HoverScenario: hover windows " + std::to_string(k - 1) +
                                  " and " + std::to_string(k) +
                                  " overlap (including their ramps) or are not sorted");
  }
}

double HoverScenario::TimeWarp(double t, int derivative) const {
  const double r = config_.ramp;
  switch (derivative) {
    case 0: {
      double s = t;
      for (const auto& w : config_.hover) s -= Bump(w, r, t, -1) - Bump(w, r, 0.0, -1);
      return s;
    }
    case 1: {
      double s = 1.0;
      for (const auto& w : config_.hover) s -= Bump(w, r, t, 0);
      return s;
    }
    default: {
      double s = 0.0;
      for (const auto& w : config_.hover) s -= Bump(w, r, t, 1);
      return s;
    }
  }
}

bool HoverScenario::InHover(double t) const {
  for (const auto& w : config_.hover)
    if (t >= w.start && t <= w.end) return true;
  return false;
}

Eigen::Vector3d HoverScenario::Path(double u, int derivative) const {
  const double A = config_.ugv_a, B = config_.ugv_b, w = 2.0 * M_PI / config_.ugv_period;
  const double s1 = std::sin(w * u), c1 = std::cos(w * u);
  const double s2 = std::sin(2.0 * w * u), c2 = std::cos(2.0 * w * u);
  switch (derivative) {
    case 0:
      return {A * s1, B * s2, 0.0};
    case 1:
      return {A * w * c1, 2.0 * B * w * c2, 0.0};
    default:
      return {-A * w * w * s1, -4.0 * B * w * w * s2, 0.0};
  }
}

Eigen::Vector3d HoverScenario::JitterAt(double t, int derivative) const {
  const double k = config_.jitter_scale;
  return {Sinusoids(config_.jitter_x, k, t, derivative),
          Sinusoids(config_.jitter_y, k, t, derivative),
          Sinusoids(config_.jitter_z, k, t, derivative)};
}

Eigen::Vector3d HoverScenario::UavPosition(double t) const {
  return Path(TimeWarp(t, 0), 0) + Eigen::Vector3d(0.0, 0.0, config_.altitude) + JitterAt(t, 0);
}

Eigen::Vector3d HoverScenario::UavVelocity(double t) const {
  return Path(TimeWarp(t, 0), 1) * TimeWarp(t, 1) + JitterAt(t, 1);
}

Eigen::Vector3d HoverScenario::UavAcceleration(double t) const {
  const double s = TimeWarp(t, 0), ds = TimeWarp(t, 1), dds = TimeWarp(t, 2);
  return Path(s, 2) * (ds * ds) + Path(s, 1) * dds + JitterAt(t, 2);
}

Eigen::Matrix3d HoverScenario::UavRotation(double t) const { return angles_.Rotation(t); }

Eigen::Vector3d HoverScenario::UavBodyRate(double t) const { return angles_.BodyRate(t); }

NavState HoverScenario::UavState(double t) const {
  NavState x;
  x.q_WB = Eigen::Quaterniond(UavRotation(t)).normalized();
  x.p_W = UavPosition(t);
  x.v_W = UavVelocity(t);
  return x;
}

Eigen::Matrix<double, 6, 1> HoverScenario::UavImu(double t, const Eigen::Vector3d& g_W) const {
  return IdealImu(UavRotation(t), UavAcceleration(t), UavBodyRate(t), g_W);
}

Eigen::Vector3d HoverScenario::UgvPosition(double t) const { return Path(t, 0); }
Eigen::Vector3d HoverScenario::UgvVelocity(double t) const { return Path(t, 1); }
Eigen::Vector3d HoverScenario::UgvAcceleration(double t) const { return Path(t, 2); }

double HoverScenario::UgvYaw(double t) const {
  const Eigen::Vector3d v = UgvVelocity(t);
  return std::atan2(v.y(), v.x());
}

double HoverScenario::UgvYawRate(double t) const {
  const Eigen::Vector3d v = UgvVelocity(t), a = UgvAcceleration(t);
  return (v.x() * a.y() - v.y() * a.x()) / (v.x() * v.x() + v.y() * v.y());
}

Eigen::Matrix3d HoverScenario::UgvRotation(double t) const {
  return so3::FromRollPitchYaw(0.0, 0.0, UgvYaw(t));
}

}  // namespace kestrel::testing
