// The UAV + UGV scenario simulator (examples/uav_ugv, docs/simulator.md): stamps
// and rates as configured, every sensor's noise statistics against the truth it
// was drawn from, the field-of-view model, the hover report's latency and false
// reports, odometry drift statistics over seeds, truth/IMU consistency, and
// scenario errors that name the key and the file position.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "kestrel/error.hpp"
#include "kestrel/params_file.hpp"
#include "kestrel/so3.hpp"
#include "scenario_spec.hpp"
#include "sensor_models.hpp"
#include "test_support.hpp"

namespace kestrel::sim {
namespace {

ScenarioSpec Spec(std::vector<std::string> sets = {}) {
  return ToSpec(LoadParamsFile("", ScenarioSchema(), sets));
}

const SimStream& Find(const SimData& d, const std::string& name) {
  for (const auto& s : d.streams)
    if (s.name == name) return s;
  throw std::runtime_error("no stream " + name);
}

double Seconds(const ScenarioSpec& sp, Time stamp) { return ToSeconds(stamp) - sp.start_time; }

struct Stats {
  double mean = 0, sd = 0;
  long n = 0;
};
Stats Of(const std::vector<double>& x) {
  Stats s;
  s.n = static_cast<long>(x.size());
  for (double v : x) s.mean += v;
  s.mean /= static_cast<double>(s.n);
  for (double v : x) s.sd += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(s.sd / static_cast<double>(s.n - 1));
  return s;
}

/// The sample standard deviation of n normal draws is within 4 standard errors
/// (sigma / sqrt(2 n)) of sigma, and the mean within 4 sigma / sqrt(n) of 0.
void ExpectWhite(const std::vector<double>& residuals, double sigma, const std::string& what) {
  const Stats s = Of(residuals);
  ASSERT_GT(s.n, 100) << what;
  EXPECT_NEAR(s.sd, sigma, 4.0 * sigma / std::sqrt(2.0 * s.n)) << what;
  EXPECT_NEAR(s.mean, 0.0, 4.0 * sigma / std::sqrt(static_cast<double>(s.n))) << what;
}

TEST(Simulator, StampsAndRatesAsConfigured) {
  const ScenarioSpec sp = Spec({"duration=30", "lidar.visibility=windows", "lidar.windows=[0, 30.5]",
                                "lidar.detection_probability=1", "vo.rate_hz=33", "uwb.rate_hz=17.5"});
  const SimData d = Simulate(sp);
  const std::map<std::string, double> rates = {
      {"uav_imu", 200},  {"uav_truth", 100}, {"ugv_truth", 100}, {"ugv_odom", 10}, {"lidar", 10},
      {"uwb", 17.5},     {"altimeter", 20},  {"vo_velocity", 33}, {"hover", 10},
  };
  for (const auto& [name, rate] : rates) {
    const SimStream& s = Find(d, name);
    EXPECT_EQ(static_cast<long>(s.stamps.size()), static_cast<long>(std::floor(30 * rate + 1e-9)) + 1) << name;
    EXPECT_EQ(s.stamps.front(), FromSeconds(100.0)) << name;
    for (std::size_t i = 1; i < s.stamps.size(); ++i) {
      ASSERT_GT(s.stamps[i], s.stamps[i - 1]) << name << " #" << i;
      // Each stamp is the nearest nanosecond to start + k / rate.
      EXPECT_LE(std::abs(static_cast<double>(s.stamps[i] - s.stamps[0]) - 1e9 * i / rate), 0.5) << name;
    }
  }
}

TEST(Simulator, SensorNoiseAsConfigured) {
  const ScenarioSpec sp = Spec({"seed=3", "uwb.nlos_probability=0", "ugv.odometry.drift_rw=0",
                                "ugv.odometry.drift_rw_z=0", "ugv.odometry.yaw_drift_rw=0",
                                "lidar.visibility=windows", "lidar.windows=[0, 150]", "lidar.sigma=0.07"});
  const SimData d = Simulate(sp);
  const HoverScenario sc(sp.motion);

  // IMU: measured - ideal - true bias is white with sigma = density / sqrt(dt).
  const SimStream& imu = Find(d, "uav_imu");
  const SimStream& bias = Find(d, "uav_truth_bias");
  const double dt = 1.0 / sp.imu.rate_hz;
  std::vector<double> ra, rg;
  for (std::size_t i = 0; i < imu.stamps.size(); ++i) {
    const Eigen::Matrix<double, 6, 1> ideal = sc.UavImu(Seconds(sp, imu.stamps[i]) + 0.5 * dt, {0, 0, -sp.gravity});
    for (int k = 0; k < 3; ++k) {
      ra.push_back(imu.values[i](k) - ideal(k) - bias.values[i](k));
      rg.push_back(imu.values[i](3 + k) - ideal(3 + k) - bias.values[i](3 + k));
    }
  }
  ExpectWhite(ra, sp.imu.accel_noise / std::sqrt(dt), "accelerometer");
  ExpectWhite(rg, sp.imu.gyro_noise / std::sqrt(dt), "gyroscope");
  EXPECT_DOUBLE_EQ(imu.sigma, sp.imu.accel_noise / std::sqrt(dt));

  // Bias random walk: increments white with rw * sqrt(dt).
  std::vector<double> dba, dbg;
  for (std::size_t i = 1; i < bias.stamps.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      dba.push_back(bias.values[i](k) - bias.values[i - 1](k));
      dbg.push_back(bias.values[i](3 + k) - bias.values[i - 1](3 + k));
    }
  ExpectWhite(dba, sp.imu.accel_bias_rw * std::sqrt(dt), "accelerometer bias walk");
  ExpectWhite(dbg, sp.imu.gyro_bias_rw * std::sqrt(dt), "gyroscope bias walk");

  // UWB, altimeter (float32 ranges: rounding ~1e-7 m is far below the noise).
  std::vector<double> r;
  const SimStream& uwb = Find(d, "uwb");
  for (std::size_t i = 0; i < uwb.stamps.size(); ++i) {
    const double t = Seconds(sp, uwb.stamps[i]);
    r.push_back(uwb.values[i](0) - (sc.UavPosition(t) - sc.UgvPosition(t)).norm());
  }
  ExpectWhite(r, sp.uwb.sigma, "uwb");
  r.clear();
  const SimStream& alt = Find(d, "altimeter");
  for (std::size_t i = 0; i < alt.stamps.size(); ++i)
    r.push_back(alt.values[i](0) - sc.UavPosition(Seconds(sp, alt.stamps[i])).z());
  ExpectWhite(r, sp.altimeter.sigma, "altimeter");

  // Visual odometry, body frame.
  r.clear();
  const SimStream& vo = Find(d, "vo_velocity");
  for (std::size_t i = 0; i < vo.stamps.size(); ++i) {
    const double t = Seconds(sp, vo.stamps[i]);
    const Eigen::Vector3d e = vo.values[i].head<3>() - sc.UavRotation(t).transpose() * sc.UavVelocity(t);
    for (int k = 0; k < 3; ++k) r.push_back(e(k));
  }
  ExpectWhite(r, sp.vo.sigma, "visual odometry");

  // UGV odometry without drift: truth + white noise.
  r.clear();
  const SimStream& od = Find(d, "ugv_odom");
  for (std::size_t i = 0; i < od.stamps.size(); ++i) {
    const Eigen::Vector3d e = od.values[i].head<3>() - sc.UgvPosition(Seconds(sp, od.stamps[i]));
    for (int k = 0; k < 3; ++k) r.push_back(e(k));
  }
  ExpectWhite(r, sp.odometry.sigma, "odometry");

  // LiDAR (always visible here, no drift): UAV position + white noise, detected with p = 0.8.
  r.clear();
  const SimStream& li = Find(d, "lidar");
  for (std::size_t i = 0; i < li.stamps.size(); ++i) {
    const Eigen::Vector3d e = li.values[i].head<3>() - sc.UavPosition(Seconds(sp, li.stamps[i]));
    for (int k = 0; k < 3; ++k) r.push_back(e(k));
  }
  ExpectWhite(r, 0.07, "lidar");
  const double n = 1501, p = sp.lidar.detection_probability;
  EXPECT_NEAR(static_cast<double>(li.stamps.size()), p * n, 4.0 * std::sqrt(n * p * (1 - p)));
}

TEST(Simulator, UwbNonLineOfSightRangesArePositiveExcesses) {
  const ScenarioSpec sp = Spec({"seed=4", "uwb.nlos_probability=0.2", "uwb.nlos_bias_mean=1.0"});
  const SimData d = Simulate(sp);
  const HoverScenario sc(sp.motion);
  const SimStream& uwb = Find(d, "uwb");
  std::vector<double> r;
  for (std::size_t i = 0; i < uwb.stamps.size(); ++i) {
    const double t = Seconds(sp, uwb.stamps[i]);
    r.push_back(uwb.values[i](0) - (sc.UavPosition(t) - sc.UgvPosition(t)).norm());
  }
  // Mean excess p * mean; variance sigma^2 + p (2 - p) mean^2 (a Bernoulli-exponential mixture).
  const Stats s = Of(r);
  const double var = 0.01 + 0.2 * 1.8 * 1.0;
  EXPECT_NEAR(s.mean, 0.2, 4.0 * std::sqrt(var / s.n));
  EXPECT_NEAR(s.sd * s.sd, var, 0.25 * var);
}

TEST(Simulator, LidarSeesTheUavOnlyInsideItsFieldOfViewAndThroughTheDriftingOdometry) {
  const ScenarioSpec sp = Spec({"seed=2", "lidar.sigma=0", "ugv.odometry.sigma=0"});
  const SimData d = Simulate(sp);
  const HoverScenario sc(sp.motion);
  const SimStream& li = Find(d, "lidar");
  const SimStream& od = Find(d, "ugv_odom");
  ASSERT_GT(li.stamps.size(), 100u);
  const auto& L = sp.lidar;
  for (std::size_t i = 0; i < li.stamps.size(); ++i) {
    const double t = Seconds(sp, li.stamps[i]);
    const Eigen::Matrix3d R = sc.UgvRotation(t);
    const Eigen::Vector3d rel = R.transpose() * (sc.UavPosition(t) - sc.UgvPosition(t) - R * L.mount);
    const double elevation = std::atan2(rel.z(), std::hypot(rel.x(), rel.y())) * 180 / M_PI;
    EXPECT_GE(elevation, L.elevation_min) << t;
    EXPECT_LE(elevation, L.elevation_max) << t;
    EXPECT_GE(rel.norm(), L.min_range) << t;
    EXPECT_LE(rel.norm(), L.max_range) << t;
    // Noise-free: the detection is the relative position put through the odometry's pose
    // (the odometry shares the scan's stamp at 10 Hz): p_odom + R_odom (mount + rel).
    const std::size_t k = static_cast<std::size_t>(std::llround(t * sp.odometry.rate_hz));
    ASSERT_EQ(od.stamps[k], li.stamps[i]);
    const Eigen::Vector3d p_o = od.values[k].head<3>();
    const Eigen::Matrix3d R_o =
        Eigen::Quaterniond(od.values[k](6), od.values[k](3), od.values[k](4), od.values[k](5)).toRotationMatrix();
    EXPECT_LT((li.values[i].head<3>() - (p_o + R_o * (L.mount + rel))).norm(), 1e-9) << t;
  }
  // The UAV right above the UGV (following, elevation ~70 deg) is never seen: the
  // visible fraction is well below 1 and the gaps are long.
  double visible = 0, longest = 0;
  for (const auto& [name, v] : d.facts) {
    if (name == "lidar_visible_fraction") visible = v;
    if (name == "lidar_longest_gap_s") longest = v;
  }
  EXPECT_GT(visible, 0.1);
  EXPECT_LT(visible, 0.6);
  EXPECT_GT(longest, 15.0);
  // No detection at the start: the UAV sits on the UGV's deck.
  EXPECT_GT(Seconds(sp, li.stamps.front()), sp.motion.hover.front().start);
}

TEST(Simulator, OdometryDriftGrowsAsARandomWalkOverSeeds) {
  // Var(drift(T)) = rw^2 T per horizontal axis, estimated over 200 seeds (relative
  // standard error of a variance from 400 draws: sqrt(2 / 400) = 7 %).
  const double T = 20.0, rw = 0.05;
  std::vector<double> dx;
  for (int seed = 1; seed <= 200; ++seed) {
    ScenarioSpec sp = Spec({"duration=20", "ugv.odometry.sigma=0", "ugv.odometry.drift_rw=0.05"});
    sp.seed = static_cast<unsigned>(seed);
    sp.imu.rate_hz = 10;  // only the odometry matters here
    const SimData d = Simulate(sp);
    const HoverScenario sc(sp.motion);
    const SimStream& od = Find(d, "ugv_odom");
    const Eigen::Vector3d e = od.values.back().head<3>() - sc.UgvPosition(T);
    dx.push_back(e.x());
    dx.push_back(e.y());
  }
  const Stats s = Of(dx);
  EXPECT_NEAR(s.sd * s.sd, rw * rw * T, 4.0 * std::sqrt(2.0 / 400) * rw * rw * T);
}

TEST(Simulator, HoverReportsAreLateByTheLatencyAndWrongAtTheFalseRate) {
  ScenarioSpec sp = Spec({"hover_flag.latency=0.5", "hover_flag.false_rate=0"});
  const HoverScenario sc(sp.motion);
  const SimData late = Simulate(sp);
  const SimStream& h = Find(late, "hover");
  for (std::size_t i = 0; i < h.stamps.size(); ++i) {
    const double t = Seconds(sp, h.stamps[i]);
    if (sc.InHover(t - 0.5 - 1e-6) != sc.InHover(t - 0.5 + 1e-6)) continue;  // exactly on an edge
    EXPECT_EQ(h.values[i](0) == 1.0, sc.InHover(t - 0.5)) << t;
  }
  sp = Spec({"hover_flag.latency=0", "hover_flag.false_rate=0.1"});
  const SimData flipped = Simulate(sp);
  const SimStream& f = Find(flipped, "hover");
  double wrong = 0;
  for (std::size_t i = 0; i < f.stamps.size(); ++i)
    wrong += (f.values[i](0) == 1.0) != sc.InHover(Seconds(sp, f.stamps[i]));
  const double n = static_cast<double>(f.stamps.size());
  EXPECT_NEAR(wrong / n, 0.1, 4.0 * std::sqrt(0.1 * 0.9 / n));
}

TEST(Simulator, DeterministicPerSeedAndEachSensorHasItsOwnStream) {
  const SimData a = Simulate(Spec({"duration=20"}));
  const SimData b = Simulate(Spec({"duration=20"}));
  const SimData c = Simulate(Spec({"duration=20", "seed=2"}));
  const SimData e = Simulate(Spec({"duration=20", "lidar.sigma=0.3", "imu.accel_noise=0.05"}));
  EXPECT_EQ(Find(a, "uwb").values, Find(b, "uwb").values);
  EXPECT_EQ(Find(a, "uav_imu").values, Find(b, "uav_imu").values);
  EXPECT_NE(Find(a, "uwb").values, Find(c, "uwb").values);
  EXPECT_EQ(Find(a, "uwb").values, Find(e, "uwb").values);  // other sensors' settings
  EXPECT_EQ(Find(a, "vo_velocity").values, Find(e, "vo_velocity").values);
  EXPECT_EQ(Find(a, "lidar").stamps, Find(e, "lidar").stamps);  // noise does not move detections
}

TEST(Simulator, NoiseFreeImuIntegratesToTheTruthStream) {
  // Midpoint-attitude Euler integration of the simulator's IMU samples (noise and
  // biases off) from the truth at t0 reproduces the 100 Hz truth 10 s later, through
  // the take-off, the UGV's start, a hover and its catch-up.
  const ScenarioSpec sp = Spec({"imu.accel_noise=0", "imu.gyro_noise=0", "imu.accel_bias_rw=0",
                                "imu.gyro_bias_rw=0", "imu.accel_bias_sigma=0", "imu.gyro_bias_sigma=0"});
  const SimData d = Simulate(sp);
  const SimStream& imu = Find(d, "uav_imu");
  const SimStream& truth = Find(d, "uav_truth");
  const SimStream& vel = Find(d, "uav_truth_velocity");
  const Eigen::Vector3d g(0, 0, -sp.gravity);
  const double dt = 1.0 / sp.imu.rate_hz;
  auto pose = [&](std::size_t k, Eigen::Matrix3d* R, Eigen::Vector3d* p, Eigen::Vector3d* v) {
    const Eigen::VectorXd& x = truth.values[k];
    *p = x.head<3>();
    *R = Eigen::Quaterniond(x(6), x(3), x(4), x(5)).toRotationMatrix();
    *v = vel.values[k];
  };
  for (double t0 : {0.0, 5.0, 20.0, 30.0}) {
    Eigen::Matrix3d R, R_end;
    Eigen::Vector3d p, v, p_end, v_end;
    pose(static_cast<std::size_t>(std::llround(t0 * 100)), &R, &p, &v);
    const std::size_t first = static_cast<std::size_t>(std::llround(t0 * 200));
    for (std::size_t k = first; k < first + 2000; ++k) {
      const Eigen::Vector3d dphi = imu.values[k].tail<3>() * dt;
      const Eigen::Vector3d a = R * so3::Exp(0.5 * dphi) * imu.values[k].head<3>() + g;
      p += v * dt + 0.5 * a * dt * dt;
      v += a * dt;
      R = R * so3::Exp(dphi);
    }
    pose(static_cast<std::size_t>(std::llround((t0 + 10) * 100)), &R_end, &p_end, &v_end);
    EXPECT_LT((v - v_end).norm(), 1e-4) << "from " << t0;
    EXPECT_LT((p - p_end).norm(), 5e-4) << "from " << t0;
    EXPECT_LT(so3::Log(Eigen::Matrix3d(R.transpose() * R_end)).norm(), 1e-5) << "from " << t0;
  }
}

TEST(Simulator, ScenarioErrorsNameTheKeyAndTheFilePosition) {
  test::TempDir dir;
  const std::string file = dir.File("bad.yaml");
  test::WriteText(file,
                  "kestrel_scenario: 1\nsimulator: kestrel-uav-ugv-sim\nuav:\n  hover:\n"
                  "    windows: [22, 29, 30, 35]\nlidar:\n  elevation_min: 10\n  elevation_max: 5\n");
  auto message = [&](const std::vector<std::string>& sets) {
    try {
      ToSpec(LoadParamsFile(file, ScenarioSchema(), sets, {"kestrel_scenario", "simulator"}));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string m = message({});
  EXPECT_NE(m.find(file + ":5:"), std::string::npos) << m;
  EXPECT_NE(m.find("uav.hover.windows"), std::string::npos) << m;
  EXPECT_NE(m.find("overlap"), std::string::npos) << m;
  const std::string m2 = message({"uav.hover.windows=[22, 29]"});
  EXPECT_NE(m2.find("lidar.elevation_max"), std::string::npos) << m2;
  EXPECT_NE(m2.find(file + ":8:"), std::string::npos) << m2;
  const std::string m3 = message({"uav.hover.windows=[22, 29, 40]"});
  EXPECT_NE(m3.find("start end pairs"), std::string::npos) << m3;
  const std::string m4 = message({"lidar.visiblity=windows"});
  EXPECT_NE(m4.find("did you mean 'visibility'"), std::string::npos) << m4;
}

}  // namespace
}  // namespace kestrel::sim
