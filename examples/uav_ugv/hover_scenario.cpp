// A UAV following a UGV with hover segments (hover_scenario.hpp).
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
// s(t) = u(t - lag) - sum_k (I_k(t) - I_k(0)) + sum_k (C_k(t) - C_k(0)),
// s' = u'(t - lag) - sum_k B_k + sum_k C_k', s'' likewise, with the catch-up
// C_k(t) = d_k S(x), x = (t - b_k - r) / T clamped to [0, 1] (a smoothstep
// whose derivative d_k S'(x) / T is the extra path speed).
// The UGV's u(t) is the running integral of a rise (the rising half of a bump
// that reaches 1 at ugv_start + ugv_start_ramp and stays there): u(t) = R(t) - R(0).
//
// Repetition with period P: copy n >= 1 of the windows adds the same terms at
// t - n P (its I and C are 0 at t = 0, since it begins after the first period).
// Copy n can be in progress only for t in [a_0 - r + n P, a_0 - r + (n+1) P)
// (a_0 the first window's start): the last window's catch-up ends before the
// next copy's first ramp. So at t only copy n = floor((t - a_0 + r) / P) is
// evaluated; the copies before it are complete and add their net delay each,
// sum_k (-d_k + d_k) = 0 with catch-up, -sum_k d_k without. The windows
// themselves (copy 0) are evaluated as without repetition, so the first period
// is the same motion bit for bit.
#include "hover_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "kestrel/so3.hpp"

namespace kestrel::sim {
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

/// S(x(t)), x = (t - t0) / T clamped to [0, 1], and its time derivatives
/// (derivative 0, 1, 2): a C2 transition from 0 to 1 over [t0, t0 + T].
double Transition(double t, double t0, double T, int derivative) {
  if (t <= t0) return 0.0;
  if (t >= t0 + T) return derivative == 0 ? 1.0 : 0.0;
  const double x = (t - t0) / T;
  return Smoothstep(x, derivative) / std::pow(T, derivative);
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

// testing::SmoothScenario::Axis{offset, a1, f1 (Hz), ph1, a2, f2 (Hz), ph2, rate}.
testing::SmoothScenario::Axis HoverScenario::DefaultRoll() {
  return {0.0, 0.06, 0.13, 0.0, 0.03, 0.41, 0.4, 0.0};
}
testing::SmoothScenario::Axis HoverScenario::DefaultPitch() {
  return {0.0, 0.05, 0.11, 1.0, 0.035, 0.37, 2.0, 0.0};
}
testing::SmoothScenario::Axis HoverScenario::DefaultYaw() {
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
    if (k > 0 && h[k - 1].end + config_.ramp + config_.catch_up > h[k].start - config_.ramp)
      throw std::invalid_argument("HoverScenario: hover windows " + std::to_string(k - 1) +
                                  " and " + std::to_string(k) +
                                  " overlap (including their ramps and catch-up) or are not sorted");
    if (config_.ugv_start_ramp > 0.0 &&
        h[k].start - config_.ramp - config_.follow_lag < config_.ugv_start + config_.ugv_start_ramp)
      throw std::invalid_argument("HoverScenario: hover window " + std::to_string(k) +
                                  " begins (ramp and follow lag included) before the UGV is up to speed at " +
                                  std::to_string(config_.ugv_start + config_.ugv_start_ramp) + " s");
  }
  for (double v : {config_.follow_lag, config_.catch_up, config_.ugv_start_ramp,
                   config_.takeoff_duration})
    if (!(v >= 0.0) || !std::isfinite(v))
      throw std::invalid_argument(
          "HoverScenario: follow_lag, catch_up, ugv_start_ramp and takeoff_duration must be >= 0");
  const double P = config_.hover_period;
  if (!(P >= 0.0) || !std::isfinite(P))
    throw std::invalid_argument("HoverScenario: hover_period must be >= 0");
  if (P > 0.0 && !h.empty()) {
    const double last_end = h.back().end + config_.ramp + config_.catch_up;
    const double next_ramp = h.front().start - config_.ramp + P;  // the first copy's first ramp
    if (last_end > next_ramp || !(next_ramp > 0.0))
      throw std::invalid_argument(
          "HoverScenario: the hover windows repeat every hover_period = " + std::to_string(P) +
          " s, but the last one ends (ramp and catch-up included) at " + std::to_string(last_end) +
          " s, after the first one's copy begins its ramp at " + std::to_string(next_ramp) + " s");
  }
}

double HoverScenario::UgvWarp(double t, int derivative) const {
  const double r = config_.ugv_start_ramp;
  if (!(r > 0.0)) return derivative == 0 ? t : derivative == 1 ? 1.0 : 0.0;
  const Window rise{config_.ugv_start + r, std::numeric_limits<double>::infinity()};
  if (derivative == 0) return Bump(rise, r, t, -1) - Bump(rise, r, 0.0, -1);
  return Bump(rise, r, t, derivative - 1);
}

double HoverScenario::TimeWarp(double t, int derivative) const {
  const double r = config_.ramp, T = config_.catch_up;
  double s = UgvWarp(t - config_.follow_lag, derivative);
  for (const auto& w : config_.hover) {
    if (derivative == 0) s -= Bump(w, r, t, -1) - Bump(w, r, 0.0, -1);
    else s -= Bump(w, r, t, derivative - 1);
    if (T > 0.0) {
      const double delay = (w.end - w.start) + r, t0 = w.end + r;
      if (derivative == 0) s += delay * (Transition(t, t0, T, 0) - Transition(0.0, t0, T, 0));
      else s += delay * Transition(t, t0, T, derivative);
    }
  }
  if (CopyAt(t) >= 1.0) s += CopiesWarp(t, derivative);
  return s;
}

double HoverScenario::CopyAt(double t) const {
  const double P = config_.hover_period;
  if (!(P > 0.0) || config_.hover.empty()) return 0.0;
  const double first_ramp = config_.hover.front().start - config_.ramp;
  return std::max(0.0, std::floor((t - first_ramp) / P));
}

double HoverScenario::CopiesWarp(double t, int derivative) const {
  const double n = CopyAt(t);
  if (n < 1.0) return 0.0;
  const double r = config_.ramp, T = config_.catch_up, tc = t - n * config_.hover_period;
  double s = 0.0;
  for (const auto& w : config_.hover) {
    const double delay = (w.end - w.start) + r;
    if (derivative == 0) {
      // Copies 1 .. n-1 are complete: each delayed the UAV by `delay`, made up by its catch-up.
      if (!(T > 0.0)) s -= (n - 1.0) * delay;
      s -= Bump(w, r, tc, -1);
      if (T > 0.0) s += delay * Transition(tc, w.end + r, T, 0);
    } else {
      s -= Bump(w, r, tc, derivative - 1);
      if (T > 0.0) s += delay * Transition(tc, w.end + r, T, derivative);
    }
  }
  return s;
}

std::vector<HoverScenario::Window> HoverScenario::HoverWindowsUntil(double t_end) const {
  std::vector<Window> out;
  for (const auto& w : config_.hover)
    if (w.start <= t_end) out.push_back(w);
  const double P = config_.hover_period;
  if (!(P > 0.0)) return out;
  for (double n = 1.0;; n += 1.0) {
    bool any = false;
    for (const auto& w : config_.hover) {
      if (w.start + n * P > t_end) break;
      out.push_back({w.start + n * P, w.end + n * P});
      any = true;
    }
    if (!any) return out;
  }
}

double HoverScenario::FlightEnvelope(double t, int derivative) const {
  if (!(config_.takeoff_duration > 0.0)) return derivative == 0 ? 1.0 : 0.0;
  return Transition(t, config_.takeoff_start, config_.takeoff_duration, derivative);
}

double HoverScenario::Height(double t, int derivative) const {
  if (!(config_.takeoff_duration > 0.0)) return derivative == 0 ? config_.altitude : 0.0;
  const double h0 = config_.ground_height;
  return (derivative == 0 ? h0 : 0.0) + (config_.altitude - h0) * FlightEnvelope(t, derivative);
}

bool HoverScenario::InHover(double t) const {
  for (const auto& w : config_.hover)
    if (t >= w.start && t <= w.end) return true;
  const double n = CopyAt(t);
  if (n < 1.0) return false;
  const double tc = t - n * config_.hover_period;
  for (const auto& w : config_.hover)
    if (tc >= w.start && tc <= w.end) return true;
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
  return Path(TimeWarp(t, 0), 0) + Eigen::Vector3d(0.0, 0.0, Height(t, 0)) +
         FlightEnvelope(t, 0) * JitterAt(t, 0);
}

Eigen::Vector3d HoverScenario::UavVelocity(double t) const {
  return Path(TimeWarp(t, 0), 1) * TimeWarp(t, 1) + Eigen::Vector3d(0.0, 0.0, Height(t, 1)) +
         FlightEnvelope(t, 1) * JitterAt(t, 0) + FlightEnvelope(t, 0) * JitterAt(t, 1);
}

Eigen::Vector3d HoverScenario::UavAcceleration(double t) const {
  const double s = TimeWarp(t, 0), ds = TimeWarp(t, 1), dds = TimeWarp(t, 2);
  const double F = FlightEnvelope(t, 0), dF = FlightEnvelope(t, 1), ddF = FlightEnvelope(t, 2);
  return Path(s, 2) * (ds * ds) + Path(s, 1) * dds + Eigen::Vector3d(0.0, 0.0, Height(t, 2)) +
         ddF * JitterAt(t, 0) + 2.0 * dF * JitterAt(t, 1) + F * JitterAt(t, 2);
}

Eigen::Vector3d HoverScenario::UavAngles(double t, int derivative) const {
  const Eigen::Vector3d E = angles_.Angles(t, 0);
  if (!(config_.takeoff_duration > 0.0)) return derivative == 0 ? E : angles_.Angles(t, 1);
  const Eigen::Vector3d e0 = angles_.Angles(config_.takeoff_start, 0);
  if (derivative == 0) return e0 + FlightEnvelope(t, 0) * (E - e0);
  return FlightEnvelope(t, 1) * (E - e0) + FlightEnvelope(t, 0) * angles_.Angles(t, 1);
}

Eigen::Matrix3d HoverScenario::UavRotation(double t) const {
  const Eigen::Vector3d a = UavAngles(t, 0);
  return so3::FromRollPitchYaw(a(0), a(1), a(2));
}

Eigen::Vector3d HoverScenario::UavBodyRate(double t) const {
  return testing::SmoothScenario::BodyRateFromEulerRates(UavAngles(t, 0), UavAngles(t, 1));
}

NavState HoverScenario::UavState(double t) const {
  NavState x;
  x.q_WB = Eigen::Quaterniond(UavRotation(t)).normalized();
  x.p_W = UavPosition(t);
  x.v_W = UavVelocity(t);
  return x;
}

Eigen::Matrix<double, 6, 1> HoverScenario::UavImu(double t, const Eigen::Vector3d& g_W) const {
  return testing::IdealImu(UavRotation(t), UavAcceleration(t), UavBodyRate(t), g_W);
}

Eigen::Vector3d HoverScenario::UgvPosition(double t) const { return Path(UgvWarp(t, 0), 0); }
Eigen::Vector3d HoverScenario::UgvVelocity(double t) const {
  return Path(UgvWarp(t, 0), 1) * UgvWarp(t, 1);
}
Eigen::Vector3d HoverScenario::UgvAcceleration(double t) const {
  const double u = UgvWarp(t, 0), du = UgvWarp(t, 1);
  return Path(u, 2) * (du * du) + Path(u, 1) * UgvWarp(t, 2);
}

// The path tangent g'(u) never vanishes (the speed along the eight is >= 0.42 m/s
// at u' = 1), so its direction is the yaw also while the UGV stands still.
double HoverScenario::UgvYaw(double t) const {
  const Eigen::Vector3d d = Path(UgvWarp(t, 0), 1);
  return std::atan2(d.y(), d.x());
}

double HoverScenario::UgvYawRate(double t) const {
  const double u = UgvWarp(t, 0);
  const Eigen::Vector3d d = Path(u, 1), dd = Path(u, 2);
  return (d.x() * dd.y() - d.y() * dd.x()) / (d.x() * d.x() + d.y() * d.y()) * UgvWarp(t, 1);
}

Eigen::Matrix3d HoverScenario::UgvRotation(double t) const {
  return so3::FromRollPitchYaw(0.0, 0.0, UgvYaw(t));
}

}  // namespace kestrel::sim
