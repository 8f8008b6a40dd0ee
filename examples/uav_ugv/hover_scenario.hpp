// The study's motion (docs/study.md): a UAV following a ground robot (UGV) with
// hover segments, with exact analytic truth. kestrel-uav-ugv-sim samples its
// sensors from it (docs/simulator.md section 2); tests of the study's factors use
// it directly. Not part of the SDK: the engine knows no particular motion.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "kestrel/nav_state.hpp"
#include "kestrel/testing/scenario.hpp"

namespace kestrel::sim {

/// The study's setting, synthesised (times in seconds from the start, t >= 0):
///
/// - UGV: a planar figure-of-eight (Lissajous 1:2) on the floor (z = 0),
///     g(u) = (A sin(w u), B sin(2 w u), 0),  w = 2 pi / period,
///   driven at p_ugv(t) = g(t). Defaults A = 6 m, B = 3 m, period 60 s give a
///   12 m x 6 m eight at 0.42-0.89 m/s (mean ~0.64 m/s). Its attitude is a yaw
///   along its velocity (roll = pitch = 0); the speed never reaches zero, so the
///   yaw is smooth.
///
/// - UAV: follows the UGV's path `altitude` (2 m) above it, through a smooth
///   monotone time warp s(t):
///     p_uav(t) = g(s(t)) + (0, 0, altitude) + j(t),
///     s'(t) = 1 - sum_k B_k(t),  s(0) = 0,
///   where B_k is a C2 plateau bump: 0 before start_k - ramp, a quintic
///   smoothstep 6x^5 - 15x^4 + 10x^3 up to 1 at start_k, 1 on the hover window
///   [start_k, end_k], the mirrored ramp down to 0 at end_k + ramp. s(t) is the
///   exact integral (the smoothstep's antiderivative x^6 - 3x^5 + 2.5x^4), so
///   each window k delays the UAV on the path by (end_k - start_k) + ramp: it
///   holds its position while the UGV drives on, then follows it with that lag.
///   j(t) is a position-hold jitter (sums of sinusoids, a few cm at 0.3-0.7 Hz,
///   present throughout): hover velocity is small (RMS ~0.04 m/s) but not zero.
///   v = g'(s) s' + j',  a = g''(s) s'^2 + g'(s) s'' + j''  (analytic).
///   Attitude: R_WB = Rz(yaw) Ry(pitch) Rx(roll) with smooth small roll and pitch
///   (within +-0.1 rad) and a slowly varying yaw, from a testing::SmoothScenario's
///   angle axes (its position axes are unused); body rates are analytic.
///
/// Optional phases (all off by default, which gives the setting above):
///
/// - UGV start (ugv_start_ramp > 0): the UGV stands at g(0) until ugv_start and
///   speeds up to its path speed over ugv_start_ramp (its path parameter is
///   u(t) = integral of a smoothstep rise, so u' goes 0 -> 1, C2). Without it,
///   u(t) = t. The UGV's yaw is the path tangent's direction, so it is defined
///   when it stands.
/// - Follow lag (follow_lag > 0): the UAV trails the UGV on the path by
///   follow_lag seconds, s(t) = u(t - follow_lag) - (hover delays) + (catch-ups),
///   the controller lag of a follow-me autopilot.
/// - Catch-up (catch_up > 0): after window k's falling ramp the UAV makes up the
///   delay d_k = (end_k - start_k) + ramp over catch_up seconds, adding the bump
///   d_k S'(x) / catch_up to s' (x = (t - end_k - ramp) / catch_up), whose
///   integral is d_k S(x); afterwards it is back at follow_lag behind the UGV.
///   Peak speed-up: s' = 1 + 1.875 d_k / catch_up. Without it, the UAV stays
///   behind by the accumulated delays.
/// - Take-off (takeoff_duration > 0): the UAV sits ground_height above the path
///   plane (on the UGV's deck) until takeoff_start and climbs to `altitude` over
///   takeoff_duration along a quintic smoothstep; the same envelope F(t) in [0, 1]
///   scales the position-hold jitter and the attitude's motion, so on the ground
///   the UAV is still: angles = e0 + F(t) (E(t) - e0), e0 = E(takeoff_start).
/// - Repetition (hover_period > 0): the hover windows recur every hover_period
///   seconds, forever: copy n (n = 1, 2, ...) of window k is
///   [start_k + n P, end_k + n P], with its ramps and catch-up, added to s(t)
///   exactly as the windows themselves. The take-off and the UGV's start happen
///   once; the UGV drives on and the UAV keeps following, so a long run is the
///   same flight pattern again (with catch-up, each copy's delay is made up and
///   the UAV is back at follow_lag behind the UGV between copies; without it the
///   delays accumulate). The motion stays C2: copies are more plateau bumps.
///   The first period (t < start_0 - ramp + P) is exactly the motion without
///   repetition, bit for bit.
///
/// Hover windows must have end > start and their ramps (and catch-ups) must not
/// overlap (end_k + ramp + catch_up <= start_{k+1} - ramp); with a UGV start, a
/// window's rising ramp must begin after the UGV is up to speed, follow lag
/// included (start_k - ramp - follow_lag >= ugv_start + ugv_start_ramp);
/// with repetition, the last window's catch-up must end before the first window's
/// first copy begins its ramp (end_last + ramp + catch_up <= start_0 - ramp + P);
/// otherwise the constructor throws std::invalid_argument. Without a UGV start a
/// ramp may begin before t = 0 (s(0) = -follow_lag regardless).
class HoverScenario {
 public:
  struct Window {
    double start = 0, end = 0;  ///< the plateau, s'(t) == 0 for start <= t <= end
  };
  /// One sinusoid per entry: amplitude (m) * sin(2 pi f t + phase).
  struct Jitter {
    double amplitude = 0, f = 0, phase = 0;
  };
  struct Config {
    double duration = 150.0;  ///< s; informational (Duration()), truth is defined for all t
    // UGV figure-of-eight.
    double ugv_a = 6.0, ugv_b = 3.0, ugv_period = 60.0;
    // UAV.
    double ugv_start = 0.0;       ///< s, the UGV starts driving (with ugv_start_ramp > 0)
    double ugv_start_ramp = 0.0;  ///< s to reach path speed; 0: driving from t = -inf
    // UAV.
    double altitude = 2.0;  ///< m above the UGV's path
    double ramp = 1.5;      ///< s, length of each smoothstep ramp of the time warp
    double follow_lag = 0.0;  ///< s the UAV trails the UGV on the path
    double catch_up = 0.0;    ///< s to make up each hover's delay; 0: stays behind
    double takeoff_start = 0.0;     ///< s
    double takeoff_duration = 0.0;  ///< s; 0: airborne at `altitude` throughout
    double ground_height = 0.0;     ///< m above the path plane before take-off
    std::vector<Window> hover = DefaultHoverWindows();
    double hover_period = 0.0;  ///< s; > 0: the windows recur every hover_period s (0: once)
    std::vector<Jitter> jitter_x = DefaultJitterX(), jitter_y = DefaultJitterY(),
                        jitter_z = DefaultJitterZ();  ///< world x, y, z
    double jitter_scale = 1.0;  ///< multiplies every jitter amplitude (0: no jitter)
    /// Attitude: Euler angles as testing::SmoothScenario axes (rad, f in Hz).
    testing::SmoothScenario::Axis roll = DefaultRoll(), pitch = DefaultPitch(), yaw = DefaultYaw();
  };
  /// 4 windows of 6-8 s in 150 s: [22,29], [58,64], [95,103], [128,135].
  static std::vector<Window> DefaultHoverWindows();
  static std::vector<Jitter> DefaultJitterX();
  static std::vector<Jitter> DefaultJitterY();
  static std::vector<Jitter> DefaultJitterZ();
  static testing::SmoothScenario::Axis DefaultRoll();   ///< +-0.1 rad
  static testing::SmoothScenario::Axis DefaultPitch();  ///< +-0.1 rad
  static testing::SmoothScenario::Axis DefaultYaw();    ///< 0.3 +- ~0.9 rad, slow

  HoverScenario();
  explicit HoverScenario(Config config);

  const Config& config() const { return config_; }
  /// The configured windows (the first period's, without their copies).
  const std::vector<Window>& HoverWindows() const { return config_.hover; }
  /// Every window that starts at or before t_end, copies included, in time order.
  std::vector<Window> HoverWindowsUntil(double t_end) const;
  double Duration() const { return config_.duration; }

  /// The UAV's path parameter s(t) and its derivatives (derivative 0, 1, 2).
  double TimeWarp(double t, int derivative = 0) const;
  /// The UGV's path parameter u(t) and its derivatives (derivative 0, 1, 2).
  double UgvWarp(double t, int derivative = 0) const;
  /// The flight envelope F(t): 0 before take-off, 1 after it (derivative 0, 1, 2).
  double FlightEnvelope(double t, int derivative = 0) const;
  /// The UAV's height above the path plane (without jitter), derivative 0, 1, 2.
  double Height(double t, int derivative = 0) const;
  /// True inside a window's plateau (start <= t <= end), copies included, where
  /// s'(t) == 0.
  bool InHover(double t) const;

  // UAV (body frame B = IMU frame).
  Eigen::Vector3d UavPosition(double t) const;
  Eigen::Vector3d UavVelocity(double t) const;
  Eigen::Vector3d UavAcceleration(double t) const;
  Eigen::Matrix3d UavRotation(double t) const;  ///< R_WB
  Eigen::Vector3d UavBodyRate(double t) const;  ///< w_B with dR/dt = R [w_B]x
  NavState UavState(double t) const;            ///< zero biases
  /// Noise-free IMU sample (ax ay az wx wy wz): a_m = R^T (a - g_W), w_m = w_B.
  Eigen::Matrix<double, 6, 1> UavImu(double t, const Eigen::Vector3d& g_W) const;

  // UGV.
  Eigen::Vector3d UgvPosition(double t) const;
  Eigen::Vector3d UgvVelocity(double t) const;
  Eigen::Vector3d UgvAcceleration(double t) const;
  double UgvYaw(double t) const;  ///< atan2(vy, vx)
  double UgvYawRate(double t) const;
  Eigen::Matrix3d UgvRotation(double t) const;  ///< Rz(UgvYaw(t))

  /// The UGV's path g(u) and its derivatives (derivative 0, 1, 2) in u.
  Eigen::Vector3d Path(double u, int derivative = 0) const;

 private:
  Eigen::Vector3d JitterAt(double t, int derivative) const;
  /// With repetition, the copy n >= 1 whose ramps or catch-up may be in progress
  /// at t (the copies before it are complete, those after it have not begun);
  /// 0 in the first period and without repetition.
  double CopyAt(double t) const;
  /// The copies' part of s(t) (derivative 0, 1, 2): copy CopyAt(t) evaluated at
  /// t - n P, plus the net delay of the complete copies before it.
  double CopiesWarp(double t, int derivative) const;
  /// Roll, pitch, yaw of the UAV and their rates (derivative 0, 1).
  Eigen::Vector3d UavAngles(double t, int derivative) const;

  Config config_;
  testing::SmoothScenario angles_;  ///< only its attitude is used
};

}  // namespace kestrel::sim
