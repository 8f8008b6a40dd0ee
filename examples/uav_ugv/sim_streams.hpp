// The simulator's output, format-free: every sensor and truth stream as stamped
// samples in memory. Writers (csv_writer.hpp, bag_writer.hpp) turn it into
// files; the sensor models (sensor_models.hpp) fill it. A 150 s run is ~60k
// samples, a one-hour run ~1.5M: holding them is cheap and lets every writer
// see the whole set.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "kestrel/time.hpp"

namespace kestrel::sim {

/// What one stream holds; fixes the layout of SimStream::values and the ROS
/// message it becomes in a bag.
enum class StreamKind {
  kImu,       ///< ax ay az wx wy wz (body frame)         -> sensor_msgs/Imu
  kPose,      ///< x y z qx qy qz qw (world frame)        -> geometry_msgs/PoseStamped
  kOdometry,  ///< x y z qx qy qz qw vx vy vz wx wy wz    -> nav_msgs/Odometry
              ///< (pose in frame_id; twist in child_frame_id, the body)
  kPosition,  ///< x y z (frame_id)                       -> geometry_msgs/PointStamped
  kRange,     ///< range (m)                              -> sensor_msgs/Range
  kVelocity,  ///< vx vy vz (frame_id)                    -> geometry_msgs/TwistStamped (linear)
  kFlag,      ///< 0 or 1                                 -> std_msgs/Bool
  kBias,      ///< bax bay baz bgx bgy bgz (true IMU biases; CSV only, in_bag = false)
};

/// The shortest decimal text that reads back as the same double ("150", "0.1",
/// "1e-05"): what the CSV files and the resolved scenario print, so that what
/// is read back is exactly what was simulated.
std::string ShortestDecimal(double v);

/// Number of values per sample for `kind` (6, 7, 13, 3, 1, 3, 1, 6).
int ValueCount(StreamKind kind);

/// "imu", "pose", "odometry", "position", "range", "velocity", "flag", "bias" (for messages).
const char* KindName(StreamKind kind);

struct SimStream {
  std::string name;   ///< CSV file stem, e.g. "uav_imu" (uav_imu.csv)
  std::string topic;  ///< bag topic, e.g. "/uav/imu"
  StreamKind kind = StreamKind::kPosition;
  std::string frame_id;        ///< header.frame_id ("world", "uav/imu", ...)
  std::string child_frame_id;  ///< kOdometry only
  /// White-noise standard deviation of the sensor, per axis, for the message's
  /// covariance fields (0: not given). kImu: sigma = accelerometer (m/s^2),
  /// sigma2 = gyroscope (rad/s), both per sample. kOdometry: sigma = position (m).
  double sigma = 0.0, sigma2 = 0.0;
  /// kRange only: sensor_msgs/Range fields.
  std::uint8_t radiation_type = 1;  ///< 0 ultrasound, 1 infrared (ROS has no UWB value)
  double field_of_view = 0.0, min_range = 0.0, max_range = 0.0;
  /// Whether the CSV layout includes this stream (false: bag only, e.g. the UGV's
  /// odometry twist is in the bag; the CSV keeps the position columns).
  bool in_csv = true;
  /// Whether the bag includes this stream (false: CSV annotation only).
  bool in_bag = true;

  std::vector<Time> stamps;             ///< ns, strictly increasing
  std::vector<Eigen::VectorXd> values;  ///< ValueCount(kind) each
  void Add(Time t, Eigen::VectorXd v) {
    stamps.push_back(t);
    values.push_back(std::move(v));
  }
};

/// Intervals for annotation files (hover_windows.csv, lidar_windows.csv): CSV only.
struct SimIntervals {
  std::string name;  ///< file stem
  std::vector<std::pair<Time, Time>> intervals;  ///< t_start, t_end
};

struct SimData {
  std::vector<SimStream> streams;
  std::vector<SimIntervals> annotations;
  /// Statistics of the realisation for the summary (e.g. "lidar_visible_fraction").
  std::vector<std::pair<std::string, double>> facts;
};

/// The checks every writer makes before writing `s` (a simulator bug, not a user
/// error, but reported like one): as many stamps as samples, stamps strictly
/// increasing, ValueCount(kind) finite values per sample, kFlag values 0 or 1.
/// Throws kestrel::Error starting with `file` (the file being written) and naming
/// the stream and the sample index.
void CheckStream(const SimStream& s, const std::string& file);

/// The samples a bag writer writes, as (stamp, stream, sample), in stamp order (equal stamps
/// in stream order): every stream with in_bag, checked first (CheckStream; a topic; no kBias,
/// which has no ROS message; stamps in (0, max_stamp], `range` saying which for the message).
std::vector<std::tuple<Time, std::size_t, std::size_t>> BagOrder(const SimData& data, const std::string& file,
                                                                 Time max_stamp, const char* range);

}  // namespace kestrel::sim
