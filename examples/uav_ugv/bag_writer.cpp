#include "bag_writer.hpp"

#include "kestrel/error.hpp"

#if KESTREL_SIM_WITH_ROSBAG

#include <unistd.h>

#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/Bool.h>

#include "ros_message_fill.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <tuple>

namespace kestrel::sim {

namespace {

ros::Time RosTime(Time t) {
  return ros::Time(static_cast<std::uint32_t>(t / kNanosPerSecond), static_cast<std::uint32_t>(t % kNanosPerSecond));
}

std_msgs::Header MakeHeader(const SimStream& s, std::size_t i) {
  std_msgs::Header h;
  h.seq = static_cast<std::uint32_t>(i);
  h.stamp = RosTime(s.stamps[i]);
  h.frame_id = s.frame_id;
  return h;
}

// Writes sample i of stream s (already checked) to the bag.
void WriteSample(const SimStream& s, std::size_t i, rosbag::Bag* bag) {
  const Eigen::VectorXd& v = s.values[i];
  const ros::Time receive = RosTime(s.stamps[i]);
  switch (s.kind) {
    case StreamKind::kImu: {
      sensor_msgs::Imu m;
      m.header = MakeHeader(s, i);
      m.orientation.w = 1.0;
      m.orientation_covariance[0] = -1.0;  // no orientation estimate
      SetXyz(v, 0, &m.linear_acceleration);
      SetXyz(v, 3, &m.angular_velocity);
      SetDiagonal3(s.sigma * s.sigma, 3, &m.linear_acceleration_covariance);
      SetDiagonal3(s.sigma2 * s.sigma2, 3, &m.angular_velocity_covariance);
      bag->write(s.topic, receive, m);
      break;
    }
    case StreamKind::kPose: {
      geometry_msgs::PoseStamped m;
      m.header = MakeHeader(s, i);
      SetPose(v, &m.pose);
      bag->write(s.topic, receive, m);
      break;
    }
    case StreamKind::kOdometry: {
      nav_msgs::Odometry m;
      m.header = MakeHeader(s, i);
      m.child_frame_id = s.child_frame_id;
      SetPose(v, &m.pose.pose);
      SetDiagonal3(s.sigma * s.sigma, 6, &m.pose.covariance);  // rotation block and twist: 0
      SetXyz(v, 7, &m.twist.twist.linear);
      SetXyz(v, 10, &m.twist.twist.angular);
      bag->write(s.topic, receive, m);
      break;
    }
    case StreamKind::kPosition: {
      geometry_msgs::PointStamped m;
      m.header = MakeHeader(s, i);
      SetXyz(v, 0, &m.point);
      bag->write(s.topic, receive, m);
      break;
    }
    case StreamKind::kRange: {
      sensor_msgs::Range m;
      m.header = MakeHeader(s, i);
      m.radiation_type = s.radiation_type;
      m.field_of_view = static_cast<float>(s.field_of_view);
      m.min_range = static_cast<float>(s.min_range);
      m.max_range = static_cast<float>(s.max_range);
      m.range = static_cast<float>(v[0]);
      bag->write(s.topic, receive, m);
      break;
    }
    case StreamKind::kVelocity: {
      geometry_msgs::TwistStamped m;
      m.header = MakeHeader(s, i);
      SetXyz(v, 0, &m.twist.linear);
      bag->write(s.topic, receive, m);
      break;
    }
    case StreamKind::kFlag: {
      std_msgs::Bool m;
      m.data = v[0] != 0.0;
      bag->write(s.topic, receive, m);
      break;
    }
    case StreamKind::kBias: break;  // refused by WriteBag
  }
}

// Removes the temporary bag (only a regular file: never what else may sit under that name).
void RemoveTemporary(const std::string& tmp) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(tmp, ec)) std::filesystem::remove(tmp, ec);
}

}  // namespace

bool BagSupported() { return true; }

void WriteBag(const SimData& data, const std::string& path) {
  namespace fs = std::filesystem;
  constexpr Time kMax = static_cast<Time>(std::numeric_limits<std::uint32_t>::max()) * kNanosPerSecond;
  const auto order = BagOrder(data, path, kMax, "(0, 2^32) s for ROS time");

  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    fs::create_directories(parent, ec);
    if (ec || !fs::is_directory(parent))
      throw Error(path + ": cannot create the folder " + parent.string() + ": " + ec.message());
  }
  // Unique per process: two writers of one path (a rerun beside an orphan)
  // never share a temporary file.
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  try {
    rosbag::Bag bag;
    bag.open(tmp, rosbag::bagmode::Write);
    bag.setCompression(rosbag::compression::Uncompressed);
    for (const auto& [t, k, i] : order) WriteSample(data.streams[k], i, &bag);
    bag.close();  // writes the index: only now is the file a complete bag
  } catch (const std::exception& e) {
    RemoveTemporary(tmp);
    throw Error(path + ": cannot write the bag (" + tmp + "): " + e.what());
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    RemoveTemporary(tmp);
    throw Error(path + ": cannot rename the finished bag " + tmp + " to it: " + ec.message());
  }
}

}  // namespace kestrel::sim

#else  // built without librosbag_storage

namespace kestrel::sim {

bool BagSupported() { return false; }

void WriteBag(const SimData&, const std::string& path) {
  throw Error(path + ": this build has no ROS bag support (librosbag_storage was not found when it was "
                     "configured): install librosbag-storage-dev libroscpp-core-dev libstd-msgs-dev "
                     "libgeometry-msgs-dev libsensor-msgs-dev libnav-msgs-dev (scripts/install-deps.sh) and "
                     "rebuild");
}

}  // namespace kestrel::sim

#endif
