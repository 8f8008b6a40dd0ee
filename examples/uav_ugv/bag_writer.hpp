// The simulator's ROS1 bag output (Debian's librosbag_storage): every stream with
// in_bag == true becomes one topic, as a recorder would have captured it, so the
// same run can be read through the rosbag data source instead of the CSV files.
//
// Per message: header.stamp = the sample's stamp (exact: sec = t / 1e9,
// nsec = t % 1e9), bag receive time = the same stamp, header.frame_id =
// SimStream::frame_id, header.seq = 0, 1, 2, ... per topic (the rosbag source's
// message index). Messages are written in stamp order across topics (equal
// stamps in stream order), uncompressed.
//
//   kind       message                       fields filled
//   kImu       sensor_msgs/Imu               linear_acceleration, angular_velocity;
//                                            *_covariance = diag(sigma^2), diag(sigma2^2);
//                                            orientation = identity with
//                                            orientation_covariance[0] = -1 (not provided)
//   kPose      geometry_msgs/PoseStamped     pose
//   kOdometry  nav_msgs/Odometry             pose.pose, twist.twist (in child_frame_id);
//                                            pose.covariance = diag(sigma^2 x3, 0 x3),
//                                            twist.covariance = 0 (unknown)
//   kPosition  geometry_msgs/PointStamped    point
//   kRange     sensor_msgs/Range             range (float32: rounded), radiation_type,
//                                            field_of_view, min_range, max_range
//   kVelocity  geometry_msgs/TwistStamped    twist.linear (twist.angular = 0)
//   kFlag      std_msgs/Bool                 data (no header: the receive time is the stamp)
//   kBias      not allowed in a bag (a truth stream for CSV only)
//
// Covariances follow the sensor_msgs convention: all zeros = unknown, element
// 0 = -1 = not provided. sigma = 0 therefore gives an all-zero (unknown) matrix.
#pragma once

#include <string>

#include "sim_streams.hpp"

namespace kestrel::sim {

/// Whether this build can write bags (false when librosbag_storage was not found).
bool BagSupported();

/// Writes the bag to `<path>.tmp` and renames it to `path` when complete, so a
/// failed or interrupted run never leaves a partial bag under `path` (nor, on a
/// reported failure, the temporary). Creates the parent folder if needed; the
/// streams are checked (CheckStream) before anything is written. Throws
/// kestrel::Error naming `path` when a stream cannot be written (a stamp <= 0 or
/// past 2^32 s, kBias with in_bag), the file cannot be opened, written or
/// renamed, or when the build has no bag support (BagSupported() == false).
void WriteBag(const SimData& data, const std::string& path);

}  // namespace kestrel::sim
