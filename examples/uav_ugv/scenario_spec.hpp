// The UAV + UGV scenario's parameters: the YAML schema a scenario file is
// validated against (ScenarioSchema) and the typed values the sensor models
// use (ScenarioSpec). docs/simulator.md explains each model; the reference
// table there is generated from ScenarioSchema (kestrel-uav-ugv-sim --markdown).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "hover_scenario.hpp"
#include "kestrel/params.hpp"

namespace kestrel::sim {

struct ImuSpec {
  double rate_hz = 200;
  double accel_noise = 0.02, gyro_noise = 0.002;      ///< white-noise densities, per sqrt(Hz)
  double accel_bias_rw = 1e-4, gyro_bias_rw = 1e-5;   ///< bias random-walk densities
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero(), gyro_bias = Eigen::Vector3d::Zero();
  double accel_bias_sigma = 0, gyro_bias_sigma = 0;   ///< per-seed turn-on bias spread
};

struct OdometrySpec {  ///< the UGV's own LiDAR odometry (FAST-LIO in the study)
  double rate_hz = 10, sigma = 0.02;
  double drift_rw = 0.01, drift_rw_z = 0.002, yaw_drift_rw = 2e-4;  ///< per sqrt(s)
  double twist_sigma = 0.02;                                       ///< m/s
};

struct LidarSpec {  ///< the UGV's LiDAR detecting the UAV
  double rate_hz = 10, sigma = 0.05;
  Eigen::Vector3d mount = Eigen::Vector3d(0, 0, 0.5);  ///< in the UGV body frame
  std::string visibility = "field_of_view";            ///< or "windows"
  double elevation_min = -22.5, elevation_max = 22.5;  ///< deg
  double azimuth_fov = 360.0;                          ///< deg, centred on the UGV's heading
  double min_range = 1.0, max_range = 12.0;            ///< m
  double detection_probability = 0.8;
  std::vector<HoverScenario::Window> windows;  ///< visibility: windows (recurring every pattern_period)
};

struct UwbSpec {
  double rate_hz = 20, sigma = 0.1;
  double nlos_probability = 0.02, nlos_bias_mean = 0.5;  ///< exponential positive bias, m
  Eigen::Vector3d uav_antenna = Eigen::Vector3d::Zero(), ugv_antenna = Eigen::Vector3d::Zero();
};

struct RateSigma {
  double rate_hz = 20, sigma = 0.1;
};

struct HoverFlagSpec {
  double rate_hz = 10, latency = 0.3, false_rate = 0.005;
};

struct OutputSpec {
  bool bag = true, csv = false;
  std::string bag_name = "uav_ugv.bag";
  bool rosbag2 = false;                   ///< also write a ROS 2 bag folder (bag2_writer.hpp)
  std::string rosbag2_name = "uav_ugv_ros2";
  std::string rosbag2_storage = "mcap";   ///< or "sqlite3"
  std::string rosbag2_compression = "zstd";  ///< MCAP chunks: zstd, lz4 or none
};

struct ScenarioSpec {
  unsigned seed = 1;
  double duration = 150.0;    ///< s
  /// s; a longer run repeats the flight pattern: hover and LiDAR windows recur
  /// every pattern_period s (0: they happen once). Sets motion.hover_period.
  double pattern_period = 150.0;
  double start_time = 100.0;  ///< s, the data clock's stamp of t = 0
  double gravity = 9.81;
  double truth_rate_hz = 100;
  HoverScenario::Config motion;
  ImuSpec imu;
  OdometrySpec odometry;
  LidarSpec lidar;
  UwbSpec uwb;
  RateSigma altimeter{20, 0.1}, vo{30, 0.02};
  HoverFlagSpec hover_flag;
  OutputSpec output;
};

/// The scenario file's schema (without the reserved keys kestrel_scenario,
/// simulator and extends).
ParamSchema ScenarioSchema();

/// Typed values from validated parameters; checks that the schema cannot
/// express (hover windows that overlap, an empty elevation band, ...) fail with
/// the key and its file position.
ScenarioSpec ToSpec(const Params& params);

}  // namespace kestrel::sim
