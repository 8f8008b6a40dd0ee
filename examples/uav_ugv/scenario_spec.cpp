// Scenario schema and its conversion to typed values (scenario_spec.hpp).
// Defaults are the study's set-up (docs/simulator.md gives the reasons).
#include "scenario_spec.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim_streams.hpp"

namespace kestrel::sim {
namespace {

ParamSchema UgvSchema() {
  ParamSchema path;
  path.Double("a", "m", "half-length of the eight along x").Default(6.0).Min(0, false);
  path.Double("b", "m", "half-width of the eight along y").Default(3.0).Min(0, false);
  path.Double("period", "s", "time for one full eight").Default(60.0).Min(0, false).Max(86400);
  ParamSchema odom;
  odom.Double("rate_hz", "Hz", "odometry rate").Default(10.0).Min(1e-3).Max(1000);
  odom.Double("sigma", "m", "white position noise per axis").Default(0.02).Min(0);
  odom.Double("drift_rw", "m/sqrt(s)", "horizontal position drift, random walk").Default(0.01).Min(0);
  odom.Double("drift_rw_z", "m/sqrt(s)", "vertical position drift, random walk").Default(0.002).Min(0);
  odom.Double("yaw_drift_rw", "rad/sqrt(s)", "heading drift, random walk").Default(2e-4).Min(0);
  odom.Double("twist_sigma", "m/s", "white noise of the odometry's body velocity").Default(0.02).Min(0);
  ParamSchema s;
  s.Struct("path", path, "the figure-of-eight (x, y) = (a sin wu, b sin 2wu), w = 2 pi / period");
  s.Double("start", "s", "the UGV stands still until then").Default(6.0).Min(0);
  s.Double("start_ramp", "s", "time to reach path speed (0: moving from the start)").Default(3.0).Min(0);
  s.Struct("odometry", odom, "the UGV's own odometry (FAST-LIO in the study): truth + drift + noise");
  return s;
}

ParamSchema UavSchema() {
  ParamSchema takeoff;
  takeoff.Double("start", "s", "take-off begins").Default(1.0).Min(0);
  takeoff.Double("duration", "s", "climb time (0: airborne from the start)").Default(4.0).Min(0).Max(86400);
  takeoff.Double("ground_height", "m", "height above the path plane before take-off (the UGV's deck)")
      .Default(0.3);
  ParamSchema hover;
  hover.Vector("windows", 0, "s", "position-hold plateaus as start end pairs, seconds from the start")
      .Default(std::vector<double>{22, 29, 58, 64, 95, 103, 128, 135});
  hover.Double("ramp", "s", "smoothstep ramp into and out of each hover").Default(1.5).Min(0, false);
  hover.Double("jitter_scale", "", "multiplies the position-hold jitter (0: none)").Default(1.0).Min(0);
  ParamSchema s;
  s.Double("altitude", "m", "height above the UGV's path").Default(2.0).Min(0, false);
  s.Double("follow_lag", "s", "the follow controller's lag behind the UGV on the path").Default(2.0).Min(0);
  s.Double("catch_up", "s", "time to make up each hover's delay (0: stays behind)").Default(15.0).Min(0);
  s.Struct("takeoff", takeoff, "take-off from the UGV's deck");
  s.Struct("hover", hover, "autopilot position-hold segments");
  return s;
}

ParamSchema ImuSchema() {
  ParamSchema s;
  s.Double("rate_hz", "Hz", "sample rate").Default(200.0).Min(1e-3).Max(10000);
  s.Double("accel_noise", "m/s^2/sqrt(Hz)", "accelerometer white-noise density").Default(0.02).Min(0);
  s.Double("gyro_noise", "rad/s/sqrt(Hz)", "gyroscope white-noise density").Default(0.002).Min(0);
  s.Double("accel_bias_rw", "m/s^3/sqrt(Hz)", "accelerometer bias random walk").Default(1e-4).Min(0);
  s.Double("gyro_bias_rw", "rad/s^2/sqrt(Hz)", "gyroscope bias random walk").Default(1e-5).Min(0);
  s.Vector("accel_bias", 3, "m/s^2", "fixed accelerometer bias offset").Default({0, 0, 0});
  s.Vector("gyro_bias", 3, "rad/s", "fixed gyroscope bias offset").Default({0, 0, 0});
  s.Double("accel_bias_sigma", "m/s^2", "per-seed random turn-on accelerometer bias, per axis")
      .Default(0.05).Min(0);
  s.Double("gyro_bias_sigma", "rad/s", "per-seed random turn-on gyroscope bias, per axis")
      .Default(0.003).Min(0);
  return s;
}

ParamSchema LidarSchema() {
  ParamSchema s;
  s.Double("rate_hz", "Hz", "scan rate").Default(10.0).Min(1e-3).Max(1000);
  s.Double("sigma", "m", "detection (segment centroid) noise per axis").Default(0.05).Min(0);
  s.Vector("mount", 3, "m", "LiDAR position in the UGV body frame").Default({0, 0, 0.5});
  s.Enum("visibility", {"field_of_view", "windows"},
         "field_of_view: geometry decides; windows: visible exactly inside `windows`")
      .Default("field_of_view");
  s.Double("elevation_min", "deg", "lowest beam above the horizontal").Default(-22.5);
  s.Double("elevation_max", "deg", "highest beam above the horizontal").Default(22.5);
  s.Double("azimuth_fov", "deg", "horizontal field of view, centred on the heading").Default(360.0)
      .Min(0, false).Max(360);
  s.Double("min_range", "m", "closer returns are discarded").Default(1.0).Min(0);
  s.Double("max_range", "m", "farthest range at which the UAV is segmented").Default(12.0).Min(0, false);
  s.Double("detection_probability", "", "chance that a visible UAV is detected in a scan").Default(0.8)
      .Min(0).Max(1);
  s.Vector("windows", 0, "s", "visibility: windows: start end pairs, seconds from the start")
      .Default(std::vector<double>{});
  return s;
}

ParamSchema UwbSchema() {
  ParamSchema s;
  s.Double("rate_hz", "Hz", "ranging rate").Default(20.0).Min(1e-3).Max(1000);
  s.Double("sigma", "m", "line-of-sight range noise").Default(0.1).Min(0);
  s.Double("nlos_probability", "", "chance that a range is non-line-of-sight").Default(0.02).Min(0).Max(1);
  s.Double("nlos_bias_mean", "m", "mean of the exponential positive NLOS bias").Default(0.5).Min(0);
  s.Vector("uav_antenna", 3, "m", "antenna in the UAV body frame").Default({0, 0, 0});
  s.Vector("ugv_antenna", 3, "m", "antenna in the UGV body frame").Default({0, 0, 0});
  return s;
}

ParamSchema RateSigmaSchema(double rate, double sigma, const std::string& unit, const std::string& what) {
  ParamSchema s;
  s.Double("rate_hz", "Hz", "sample rate").Default(rate).Min(1e-3).Max(1000);
  s.Double("sigma", unit, what).Default(sigma).Min(0);
  return s;
}

ParamSchema HoverFlagSchema() {
  ParamSchema s;
  s.Double("rate_hz", "Hz", "report rate").Default(10.0).Min(1e-3).Max(1000);
  s.Double("latency", "s", "the report at t gives the autopilot's mode at t - latency").Default(0.3).Min(0);
  s.Double("false_rate", "", "chance that a report is wrong (flipped)").Default(0.005).Min(0).Max(1);
  return s;
}

ParamSchema OutputSchema() {
  ParamSchema s;
  s.Bool("bag", "write a ROS1 bag with standard messages").Default(true);
  s.Bool("csv", "write the CSV layout (one file per stream)").Default(false);
  s.String("bag_name", "bag file name inside the output folder").Default("uav_ugv.bag");
  s.Bool("rosbag2", "write a ROS 2 bag (a folder: metadata.yaml and one storage file) with the same messages")
      .Default(false);
  s.String("rosbag2_name", "ROS 2 bag folder name inside the output folder").Default("uav_ugv_ros2");
  s.Enum("rosbag2_storage", {"mcap", "sqlite3"}, "the ROS 2 bag's storage: MCAP (chunked, with a summary) or SQLite")
      .Default("mcap");
  s.Enum("rosbag2_compression", {"zstd", "lz4", "none"}, "MCAP chunk compression").Default("zstd");
  return s;
}

std::vector<HoverScenario::Window> Pairs(const Params& p, const std::string& name) {
  const Eigen::VectorXd v = p.Vector(name);
  if (v.size() % 2 != 0) p.Fail(name, "expected start end pairs, found " + std::to_string(v.size()) + " numbers");
  std::vector<HoverScenario::Window> w;
  for (Eigen::Index i = 0; i < v.size(); i += 2) {
    if (!(v(i + 1) > v(i)))
      p.Fail(name, "window " + std::to_string(i / 2) + " must have end > start");
    w.push_back({v(i), v(i + 1)});
  }
  return w;
}

}  // namespace

ParamSchema ScenarioSchema() {
  ParamSchema s;
  s.Int("seed", "", "random seed (kestrel simulate --seed overrides)").Default(1).Min(0);
  s.Double("duration", "s", "length of the run").Default(150.0).Min(0, false).Max(86400);
  s.Double("pattern_period", "s",
           "a longer run repeats the flight pattern: uav.hover.windows and lidar.windows recur "
           "every pattern_period s (0: they happen once)")
      .Default(150.0).Min(0).Max(86400);
  s.Double("start_time", "s", "the data clock's stamp of the first sample").Default(100.0).Min(0);
  s.Double("gravity", "m/s^2", "gravity magnitude (world z up)").Default(9.81).Min(0, false);
  s.Double("truth_rate_hz", "Hz", "motion-capture truth rate, both vehicles").Default(100.0).Min(1e-3).Max(10000);
  s.Struct("ugv", UgvSchema(), "the ground robot");
  s.Struct("uav", UavSchema(), "the quadcopter's flight");
  s.Struct("imu", ImuSchema(), "the UAV's IMU (body frame = IMU frame)");
  s.Struct("lidar", LidarSchema(), "detections of the UAV by the UGV's LiDAR");
  s.Struct("uwb", UwbSchema(), "UWB ranges UAV-UGV");
  s.Struct("altimeter", RateSigmaSchema(20, 0.1, "m", "height noise"), "the UAV's height above the floor");
  s.Struct("vo", RateSigmaSchema(30, 0.02, "m/s", "velocity noise per body axis"),
           "visual-odometry velocity in the UAV body frame");
  s.Struct("hover_flag", HoverFlagSchema(), "the autopilot's hover (position-hold) report");
  s.Struct("output", OutputSchema(), "what to write");
  return s;
}

ScenarioSpec ToSpec(const Params& p) {
  ScenarioSpec sp;
  sp.seed = static_cast<unsigned>(p.Int("seed"));
  sp.duration = p.Double("duration");
  sp.pattern_period = p.Double("pattern_period");
  sp.start_time = p.Double("start_time");
  sp.gravity = p.Double("gravity");
  sp.truth_rate_hz = p.Double("truth_rate_hz");

  const Params& ugv = p.Struct("ugv");
  auto& m = sp.motion;
  m.duration = sp.duration;
  m.ugv_a = ugv.Struct("path").Double("a");
  m.ugv_b = ugv.Struct("path").Double("b");
  m.ugv_period = ugv.Struct("path").Double("period");
  m.ugv_start = ugv.Double("start");
  m.ugv_start_ramp = ugv.Double("start_ramp");
  const Params& od = ugv.Struct("odometry");
  sp.odometry = {od.Double("rate_hz"), od.Double("sigma"), od.Double("drift_rw"),
                 od.Double("drift_rw_z"), od.Double("yaw_drift_rw"), od.Double("twist_sigma")};

  const Params& uav = p.Struct("uav");
  m.altitude = uav.Double("altitude");
  m.follow_lag = uav.Double("follow_lag");
  m.catch_up = uav.Double("catch_up");
  m.takeoff_start = uav.Struct("takeoff").Double("start");
  m.takeoff_duration = uav.Struct("takeoff").Double("duration");
  m.ground_height = uav.Struct("takeoff").Double("ground_height");
  const Params& hv = uav.Struct("hover");
  m.hover = Pairs(hv, "windows");
  m.ramp = hv.Double("ramp");
  m.jitter_scale = hv.Double("jitter_scale");
  try {  // the windows alone first, then their repetition
    HoverScenario check(m);
  } catch (const std::invalid_argument& e) {
    std::string why = e.what();
    if (why.rfind("HoverScenario: ", 0) == 0) why = why.substr(15);
    hv.Fail("windows", why + " (uav.hover.ramp, uav.catch_up, uav.follow_lag and ugv.start count)");
  }
  m.hover_period = sp.pattern_period;
  try {
    HoverScenario check(m);
  } catch (const std::invalid_argument&) {
    const double span = m.hover.back().end + m.ramp + m.catch_up - (m.hover.front().start - m.ramp);
    p.Fail("pattern_period", "the hover windows take " + ShortestDecimal(span) +
                                 " s from the first one's rising ramp to the last one's catch-up "
                                 "(uav.hover.ramp, uav.catch_up count): a period must be at least that "
                                 "long, and its copies must begin after t = 0 (0: no repetition)");
  }

  const Params& imu = p.Struct("imu");
  sp.imu = {imu.Double("rate_hz"),        imu.Double("accel_noise"),    imu.Double("gyro_noise"),
            imu.Double("accel_bias_rw"),  imu.Double("gyro_bias_rw"),   imu.Vector3("accel_bias"),
            imu.Vector3("gyro_bias"),     imu.Double("accel_bias_sigma"), imu.Double("gyro_bias_sigma")};

  const Params& l = p.Struct("lidar");
  auto& ls = sp.lidar;
  ls.rate_hz = l.Double("rate_hz");
  ls.sigma = l.Double("sigma");
  ls.mount = l.Vector3("mount");
  ls.visibility = l.String("visibility");
  ls.elevation_min = l.Double("elevation_min");
  ls.elevation_max = l.Double("elevation_max");
  ls.azimuth_fov = l.Double("azimuth_fov");
  ls.min_range = l.Double("min_range");
  ls.max_range = l.Double("max_range");
  ls.detection_probability = l.Double("detection_probability");
  ls.windows = Pairs(l, "windows");
  if (!(ls.elevation_max > ls.elevation_min))
    l.Fail("elevation_max", "must be above elevation_min (" + std::to_string(ls.elevation_min) + ")");
  if (!(ls.max_range > ls.min_range)) l.Fail("max_range", "must be above min_range");
  if (ls.visibility == "windows" && ls.windows.empty())
    l.Fail("windows", "visibility: windows needs at least one start end pair");

  const Params& u = p.Struct("uwb");
  sp.uwb = {u.Double("rate_hz"), u.Double("sigma"), u.Double("nlos_probability"),
            u.Double("nlos_bias_mean"), u.Vector3("uav_antenna"), u.Vector3("ugv_antenna")};
  sp.altimeter = {p.Struct("altimeter").Double("rate_hz"), p.Struct("altimeter").Double("sigma")};
  sp.vo = {p.Struct("vo").Double("rate_hz"), p.Struct("vo").Double("sigma")};
  const Params& h = p.Struct("hover_flag");
  sp.hover_flag = {h.Double("rate_hz"), h.Double("latency"), h.Double("false_rate")};
  const Params& o = p.Struct("output");
  sp.output = {o.Bool("bag"), o.Bool("csv"), o.String("bag_name"), o.Bool("rosbag2"), o.String("rosbag2_name"),
               o.String("rosbag2_storage"), o.String("rosbag2_compression")};
  if (!sp.output.bag && !sp.output.csv && !sp.output.rosbag2)
    o.Fail("bag", "nothing to write: set output.bag, output.rosbag2 or output.csv");
  if (sp.output.bag_name.empty() || sp.output.bag_name.find('/') != std::string::npos)
    o.Fail("bag_name", "expected a file name without folders");
  if (sp.output.rosbag2_name.empty() || sp.output.rosbag2_name.find('/') != std::string::npos ||
      sp.output.rosbag2_name == "." || sp.output.rosbag2_name == "..")
    o.Fail("rosbag2_name", "expected a folder name without '/'");
  return sp;
}

}  // namespace kestrel::sim
