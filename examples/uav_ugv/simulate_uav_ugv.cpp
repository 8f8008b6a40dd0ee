// kestrel-uav-ugv-sim: writes a synthetic version of the study's data set
// (docs/study.md): a UAV following a ground robot (UGV) ~2 m above its figure-of-eight
// path, with hover segments (kestrel::testing::HoverScenario). Files (CSV, header
// row, stamp column t in seconds on the data's own clock, starting at 100 s):
//   uav_imu.csv            imu       200 Hz  specific force + angular rate, white noise,
//                                           constant bias offsets + bias random walk
//   uav_truth.csv          pose      100 Hz  true UAV pose (t x y z qx qy qz qw)
//   uav_truth_velocity.csv velocity  100 Hz  true UAV velocity, world frame
//   uav_truth_bias.csv               IMU rate, the true biases (bax .. bgz)
//   ugv_truth.csv          pose      100 Hz  true UGV pose (yaw along its velocity)
//   ugv_odom.csv           position   10 Hz  UGV position + white noise
//   lidar.csv              position   10 Hz  UAV world position + white noise, only
//                                           inside the visibility windows, with
//                                           random missed detections
//   uwb.csv                range      20 Hz  |p_uav - p_ugv| + noise (+ optional outliers);
//                                           antennas at the body origins
//   altimeter.csv          range      20 Hz  UAV z (flat floor at z = 0) + noise
//   vo_velocity.csv        velocity   30 Hz  UAV velocity in the BODY frame, R_WB^T v_W + noise
//   hover.csv              flag       10 Hz  1 inside a hover window (autopilot report),
//                                           optional latency and false reports
//   hover_windows.csv      t_start,t_end     the true hover plateaus that begin within
//                                           the data (data clock)
//   lidar_windows.csv      t_start,t_end     the LiDAR visibility windows (data clock)
// Defaults (150 s): hover plateaus [22,29] [58,64] [95,103] [128,135] s (1.5 s
// smoothstep ramps); LiDAR visible 40 % of the time in 4 evenly spaced blocks
// [0,15] [37.5,52.5] [75,90] [112.5,127.5] s, so every hover falls in a LiDAR gap
// of 22.5 s (the case the hover factor is for). The blocks scale with --duration,
// the hover windows do not. --hover-false-rate flips each hover report with that
// probability (false hovers and missed hovers alike).
// Each IMU sample stamped t_k holds the value at the middle of [t_k, t_k+dt),
// the interval a zero-order-hold integrator applies it to. Every sensor draws
// from its own random stream (seeded from --seed and the sensor), so changing
// one sensor's options does not change the others' noise.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "kestrel/testing/hover_scenario.hpp"
#include "kestrel/time.hpp"

namespace {

using kestrel::testing::HoverScenario;
using Window = HoverScenario::Window;

constexpr double kT0 = 100.0;  // stamps start at 100 s: the data's own clock

std::string Stamp(double t) { return kestrel::FormatSeconds(kestrel::FromSeconds(kT0 + t)); }

/// Flattened start,end pairs (seconds from the start) to windows.
std::vector<Window> ToWindows(const std::vector<double>& flat) {
  std::vector<Window> w;
  for (std::size_t i = 0; i + 1 < flat.size(); i += 2) w.push_back({flat[i], flat[i + 1]});
  return w;
}

bool Inside(const std::vector<Window>& windows, double t) {
  for (const auto& w : windows)
    if (t >= w.start && t < w.end) return true;
  return false;
}

/// An independent random stream per sensor.
struct Stream {
  Stream(unsigned seed, unsigned id) {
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
  std::mt19937 rng;
  std::normal_distribution<double> n01{0.0, 1.0};
  std::uniform_real_distribution<double> u01{0.0, 1.0};
};

/// Calls f(k, t) for t = k / rate, k = 0, 1, ... while t <= duration.
template <typename F>
long ForEachSample(double rate, double duration, F f) {
  long k = 0;
  for (; k / rate <= duration + 1e-9; ++k) f(k, k / rate);
  return k;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Generate the synthetic UAV + UGV hover data set (CSV)"};
  std::string out = "uav_ugv_data";
  unsigned seed = 1;
  double duration = 150.0, imu_hz = 200.0, truth_hz = 100.0;
  double accel_nd = 0.02, gyro_nd = 0.002, accel_rw = 1e-4, gyro_rw = 1e-5;
  std::vector<double> accel_bias{0.05, -0.04, 0.08}, gyro_bias{0.003, -0.002, 0.004};
  double odom_hz = 10.0, odom_sigma = 0.1;
  double lidar_hz = 10.0, lidar_sigma = 0.1, lidar_fraction = 0.4, lidar_miss = 0.2;
  int lidar_blocks = 4;
  std::vector<double> lidar_windows_flat;
  double uwb_hz = 20.0, uwb_sigma = 0.1, uwb_outlier_fraction = 0.0, uwb_outlier_offset = 2.0;
  double alt_hz = 20.0, alt_sigma = 0.1;
  double vo_hz = 30.0, vo_sigma = 0.02;
  double hover_hz = 10.0, hover_latency = 0.0, hover_false = 0.0;
  HoverScenario::Config config;
  std::vector<double> hover_windows_flat;
  std::ostringstream hover_default;
  for (const auto& w : config.hover) {
    hover_windows_flat.push_back(w.start);
    hover_windows_flat.push_back(w.end);
    hover_default << " " << w.start << " " << w.end;
  }

  app.add_option("-o,--output", out, "output folder");
  app.add_option("--seed", seed, "random seed");
  app.add_option("--duration", duration, "seconds")->check(CLI::PositiveNumber);
  app.add_option("--imu-rate", imu_hz, "Hz")->check(CLI::PositiveNumber);
  app.add_option("--truth-rate", truth_hz, "Hz")->check(CLI::PositiveNumber);
  app.add_option("--accel-noise", accel_nd, "m/s^2/sqrt(Hz)")->check(CLI::NonNegativeNumber);
  app.add_option("--gyro-noise", gyro_nd, "rad/s/sqrt(Hz)")->check(CLI::NonNegativeNumber);
  app.add_option("--accel-bias-rw", accel_rw, "m/s^3/sqrt(Hz)")->check(CLI::NonNegativeNumber);
  app.add_option("--gyro-bias-rw", gyro_rw, "rad/s^2/sqrt(Hz)")->check(CLI::NonNegativeNumber);
  app.add_option("--accel-bias", accel_bias, "initial accel bias, m/s^2 (3 values)")->expected(3);
  app.add_option("--gyro-bias", gyro_bias, "initial gyro bias, rad/s (3 values)")->expected(3);
  app.add_option(
         "--hover-windows", hover_windows_flat,
         "hover plateaus as start end pairs, s from the start; default" + hover_default.str())
      ->expected(2, 1000)
      ->type_name("START END ...");
  bool no_hover = false;
  app.add_flag("--no-hover", no_hover, "no hover windows (the UAV follows the UGV throughout)");
  app.add_option("--hover-ramp", config.ramp, "s, smoothstep ramp into/out of each hover")
      ->check(CLI::PositiveNumber);
  app.add_option("--altitude", config.altitude, "m, UAV height above the UGV's path");
  app.add_option("--jitter-scale", config.jitter_scale,
                 "multiplies the UAV position-hold jitter (0: none)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--ugv-odom-rate", odom_hz, "Hz")->check(CLI::PositiveNumber);
  app.add_option("--ugv-odom-sigma", odom_sigma, "m")->check(CLI::NonNegativeNumber);
  app.add_option("--lidar-rate", lidar_hz, "Hz")->check(CLI::PositiveNumber);
  app.add_option("--lidar-sigma", lidar_sigma, "m")->check(CLI::NonNegativeNumber);
  app.add_option("--lidar-visible-fraction", lidar_fraction,
                 "fraction of the time the UAV is visible (in --lidar-blocks blocks)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--lidar-blocks", lidar_blocks,
                 "number of evenly spaced visibility blocks (block i starts at i*duration/n)")
      ->check(CLI::PositiveNumber);
  app.add_option("--lidar-windows", lidar_windows_flat,
                 "explicit visibility windows as start end pairs, s from the start "
                 "(overrides --lidar-visible-fraction and --lidar-blocks)")
      ->expected(2, 1000)
      ->type_name("START END ...");
  app.add_option("--lidar-miss", lidar_miss, "probability of a missed detection")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--uwb-rate", uwb_hz, "Hz")->check(CLI::PositiveNumber);
  app.add_option("--uwb-sigma", uwb_sigma, "m")->check(CLI::NonNegativeNumber);
  app.add_option("--uwb-outlier-fraction", uwb_outlier_fraction,
                 "probability that a range gets --uwb-outlier-offset added")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--uwb-outlier-offset", uwb_outlier_offset, "m");
  app.add_option("--altimeter-rate", alt_hz, "Hz")->check(CLI::PositiveNumber);
  app.add_option("--altimeter-sigma", alt_sigma, "m")->check(CLI::NonNegativeNumber);
  app.add_option("--vo-rate", vo_hz, "Hz")->check(CLI::PositiveNumber);
  app.add_option("--vo-sigma", vo_sigma, "m/s, per body axis")->check(CLI::NonNegativeNumber);
  app.add_option("--hover-rate", hover_hz, "Hz")->check(CLI::PositiveNumber);
  app.add_option("--hover-latency", hover_latency,
                 "s; the flag at t reports the hover state at t - latency");
  app.add_option("--hover-false-rate", hover_false,
                 "probability that a hover report is wrong (the flag is flipped)")
      ->check(CLI::Range(0.0, 1.0));
  CLI11_PARSE(app, argc, argv);

  if (hover_windows_flat.size() % 2 != 0 || lidar_windows_flat.size() % 2 != 0) {
    std::cerr << "--hover-windows and --lidar-windows take start end pairs\n";
    return 2;
  }
  config.duration = duration;
  config.hover = no_hover ? std::vector<Window>{} : ToWindows(hover_windows_flat);
  std::vector<Window> lidar_windows;
  if (!lidar_windows_flat.empty()) {
    lidar_windows = ToWindows(lidar_windows_flat);
  } else if (lidar_fraction > 0.0) {
    const double period = duration / lidar_blocks;
    for (int i = 0; i < lidar_blocks; ++i)
      lidar_windows.push_back({i * period, i * period + lidar_fraction * period});
  }

  std::unique_ptr<HoverScenario> scenario_ptr;
  try {
    scenario_ptr = std::make_unique<HoverScenario>(config);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  const HoverScenario& sc = *scenario_ptr;

  std::filesystem::create_directories(out);
  const Eigen::Vector3d g(0, 0, -9.81);
  const char* names[] = {"uav_imu",        "uav_truth", "uav_truth_velocity",
                         "uav_truth_bias", "ugv_truth", "ugv_odom",
                         "lidar",          "uwb",       "altimeter",
                         "vo_velocity",    "hover",     "hover_windows",
                         "lidar_windows"};
  constexpr int kFiles = sizeof names / sizeof names[0];
  std::ofstream f[kFiles];
  for (int i = 0; i < kFiles; ++i) {
    f[i].open(out + "/" + names[i] + ".csv");
    if (!f[i]) {
      std::cerr << out << "/" << names[i] << ".csv: cannot write\n";
      return 1;
    }
  }
  auto& imu = f[0];
  auto& truth = f[1];
  auto& truth_vel = f[2];
  auto& bias = f[3];
  auto& ugv_truth = f[4];
  auto& odom = f[5];
  auto& lidar = f[6];
  auto& uwb = f[7];
  auto& alt = f[8];
  auto& vo = f[9];
  auto& hover = f[10];
  auto& hover_win = f[11];
  auto& lidar_win = f[12];
  imu << "t,ax,ay,az,wx,wy,wz\n";
  truth << "t,x,y,z,qx,qy,qz,qw\n";
  truth_vel << "t,vx,vy,vz\n";
  bias << "t,bax,bay,baz,bgx,bgy,bgz\n";
  ugv_truth << "t,x,y,z,qx,qy,qz,qw\n";
  odom << "t,x,y,z\n";
  lidar << "t,x,y,z\n";
  uwb << "t,range\n";
  alt << "t,range\n";
  vo << "t,vx,vy,vz\n";
  hover << "t,value\n";
  hover_win << "t_start,t_end\n";
  lidar_win << "t_start,t_end\n";
  char line[512];

  // IMU and its biases.
  Stream imu_rng(seed, 1), bias_rng(seed, 2);
  Eigen::Vector3d ba(accel_bias[0], accel_bias[1], accel_bias[2]);
  Eigen::Vector3d bg(gyro_bias[0], gyro_bias[1], gyro_bias[2]);
  const double dt = 1.0 / imu_hz;
  const long n_imu = static_cast<long>(std::floor(duration * imu_hz + 1e-9)) + 1;
  for (long k = 0; k < n_imu; ++k) {
    const double t = k * dt;
    const Eigen::Matrix<double, 6, 1> m = sc.UavImu(t + 0.5 * dt, g);
    const Eigen::Vector3d a = m.head<3>() + ba + imu_rng.Normal3(accel_nd / std::sqrt(dt));
    const Eigen::Vector3d w = m.tail<3>() + bg + imu_rng.Normal3(gyro_nd / std::sqrt(dt));
    const std::string ts = Stamp(t);
    std::snprintf(line, sizeof line, "%s,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", ts.c_str(), a.x(), a.y(),
                  a.z(), w.x(), w.y(), w.z());
    imu << line;
    std::snprintf(line, sizeof line, "%s,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", ts.c_str(), ba.x(),
                  ba.y(), ba.z(), bg.x(), bg.y(), bg.z());
    bias << line;
    ba += bias_rng.Normal3(accel_rw * std::sqrt(dt));
    bg += bias_rng.Normal3(gyro_rw * std::sqrt(dt));
  }

  // Truth.
  const long n_truth = ForEachSample(truth_hz, duration, [&](long, double t) {
    const std::string ts = Stamp(t);
    const Eigen::Vector3d p = sc.UavPosition(t), v = sc.UavVelocity(t);
    const Eigen::Quaterniond q(sc.UavRotation(t));
    std::snprintf(line, sizeof line, "%s,%.9f,%.9f,%.9f,%.12f,%.12f,%.12f,%.12f\n", ts.c_str(),
                  p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w());
    truth << line;
    std::snprintf(line, sizeof line, "%s,%.9f,%.9f,%.9f\n", ts.c_str(), v.x(), v.y(), v.z());
    truth_vel << line;
    const Eigen::Vector3d pu = sc.UgvPosition(t);
    const Eigen::Quaterniond qu(sc.UgvRotation(t));
    std::snprintf(line, sizeof line, "%s,%.9f,%.9f,%.9f,%.12f,%.12f,%.12f,%.12f\n", ts.c_str(),
                  pu.x(), pu.y(), pu.z(), qu.x(), qu.y(), qu.z(), qu.w());
    ugv_truth << line;
  });

  // UGV odometry.
  Stream odom_rng(seed, 3);
  const long n_odom = ForEachSample(odom_hz, duration, [&](long, double t) {
    const Eigen::Vector3d p = sc.UgvPosition(t) + odom_rng.Normal3(odom_sigma);
    std::snprintf(line, sizeof line, "%s,%.6f,%.6f,%.6f\n", Stamp(t).c_str(), p.x(), p.y(), p.z());
    odom << line;
  });

  // LiDAR detections of the UAV (world frame), inside the visibility windows.
  Stream lidar_rng(seed, 4);
  long n_lidar = 0, n_lidar_visible = 0;
  ForEachSample(lidar_hz, duration, [&](long, double t) {
    if (!Inside(lidar_windows, t)) return;
    ++n_lidar_visible;
    // The noise is drawn before the miss decision and every slot draws both, so
    // --lidar-miss does not change the noise of the detections that are kept.
    const Eigen::Vector3d p = sc.UavPosition(t) + lidar_rng.Normal3(lidar_sigma);
    if (lidar_rng.Bernoulli(lidar_miss)) return;
    std::snprintf(line, sizeof line, "%s,%.6f,%.6f,%.6f\n", Stamp(t).c_str(), p.x(), p.y(), p.z());
    lidar << line;
    ++n_lidar;
  });

  // UWB ranges UAV-UGV (antennas at the body origins).
  Stream uwb_rng(seed, 5);
  long n_outliers = 0;
  const long n_uwb = ForEachSample(uwb_hz, duration, [&](long, double t) {
    double r = (sc.UavPosition(t) - sc.UgvPosition(t)).norm() + uwb_rng.Normal(uwb_sigma);
    if (uwb_rng.Bernoulli(uwb_outlier_fraction)) {
      r += uwb_outlier_offset;
      ++n_outliers;
    }
    std::snprintf(line, sizeof line, "%s,%.6f\n", Stamp(t).c_str(), r);
    uwb << line;
  });

  // Altimeter: height above the flat floor z = 0.
  Stream alt_rng(seed, 6);
  const long n_alt = ForEachSample(alt_hz, duration, [&](long, double t) {
    const double h = sc.UavPosition(t).z() + alt_rng.Normal(alt_sigma);
    std::snprintf(line, sizeof line, "%s,%.6f\n", Stamp(t).c_str(), h);
    alt << line;
  });

  // Visual-odometry velocity in the body frame.
  Stream vo_rng(seed, 7);
  const long n_vo = ForEachSample(vo_hz, duration, [&](long, double t) {
    const Eigen::Vector3d v =
        sc.UavRotation(t).transpose() * sc.UavVelocity(t) + vo_rng.Normal3(vo_sigma);
    std::snprintf(line, sizeof line, "%s,%.6f,%.6f,%.6f\n", Stamp(t).c_str(), v.x(), v.y(), v.z());
    vo << line;
  });

  // Autopilot hover reports.
  Stream hover_rng(seed, 8);
  long n_hover_on = 0, n_hover_wrong = 0;
  const long n_hover = ForEachSample(hover_hz, duration, [&](long, double t) {
    bool on = sc.InHover(t - hover_latency);
    if (hover_rng.Bernoulli(hover_false)) on = !on;
    n_hover_on += on;
    n_hover_wrong += on != sc.InHover(t);
    std::snprintf(line, sizeof line, "%s,%d\n", Stamp(t).c_str(), on ? 1 : 0);
    hover << line;
  });

  long n_windows = 0;  // those that begin within the data (not clipped)
  for (const auto& w : sc.HoverWindows()) {
    if (w.start > duration) continue;
    hover_win << Stamp(w.start) << "," << Stamp(w.end) << "\n";
    ++n_windows;
  }
  double visible = 0.0;
  for (const auto& w : lidar_windows) {
    lidar_win << Stamp(w.start) << "," << Stamp(w.end) << "\n";
    visible += std::max(0.0, std::min(w.end, duration) - std::max(w.start, 0.0));
  }

  std::cout << "wrote " << duration << " s to " << out << ": " << n_imu << " IMU, " << n_truth
            << " truth, " << n_odom << " UGV odom, " << n_lidar << "/" << n_lidar_visible
            << " LiDAR (visible " << std::lround(100.0 * visible / duration) << " % in "
            << lidar_windows.size() << " windows), " << n_uwb << " UWB (" << n_outliers
            << " outliers), " << n_alt << " altimeter, " << n_vo << " VO, " << n_hover
            << " hover flags (" << n_hover_on << " on, " << n_hover_wrong << " wrong), "
            << n_windows << " hover windows\n";
  return 0;
}
