#include "bag2_writer.hpp"

#include <algorithm>
#include <limits>
#include <tuple>

#include "bag2.hpp"
#include "kestrel/error.hpp"
#include "ros2_messages.hpp"
#include "ros_message_fill.hpp"

namespace kestrel::sim {

namespace {

namespace m2 = rosbag2::msg;

m2::Header MakeHeader(const SimStream& s, std::size_t i) {
  m2::Header h;
  h.stamp.sec = static_cast<std::int32_t>(s.stamps[i] / kNanosPerSecond);
  h.stamp.nanosec = static_cast<std::uint32_t>(s.stamps[i] % kNanosPerSecond);
  h.frame_id = s.frame_id;
  return h;
}

const char* TypeOf(StreamKind kind) {
  switch (kind) {
    case StreamKind::kImu: return m2::TypeName<m2::Imu>();
    case StreamKind::kPose: return m2::TypeName<m2::PoseStamped>();
    case StreamKind::kOdometry: return m2::TypeName<m2::Odometry>();
    case StreamKind::kPosition: return m2::TypeName<m2::PointStamped>();
    case StreamKind::kRange: return m2::TypeName<m2::Range>();
    case StreamKind::kVelocity: return m2::TypeName<m2::TwistStamped>();
    case StreamKind::kFlag: return m2::TypeName<m2::Bool>();
    case StreamKind::kBias: break;
  }
  return "";
}

// Sample i of stream s as CDR; the fields as the ROS1 writer fills them (bag_writer.hpp).
std::vector<std::uint8_t> Serialise(const SimStream& s, std::size_t i) {
  const Eigen::VectorXd& v = s.values[i];
  switch (s.kind) {
    case StreamKind::kImu: {
      m2::Imu m;
      m.header = MakeHeader(s, i);
      m.orientation_covariance[0] = -1.0;  // no orientation estimate (orientation = identity)
      SetXyz(v, 0, &m.linear_acceleration);
      SetXyz(v, 3, &m.angular_velocity);
      SetDiagonal3(s.sigma * s.sigma, 3, &m.linear_acceleration_covariance);
      SetDiagonal3(s.sigma2 * s.sigma2, 3, &m.angular_velocity_covariance);
      return rosbag2::ToCdr(m);
    }
    case StreamKind::kPose: {
      m2::PoseStamped m;
      m.header = MakeHeader(s, i);
      SetPose(v, &m.pose);
      return rosbag2::ToCdr(m);
    }
    case StreamKind::kOdometry: {
      m2::Odometry m;
      m.header = MakeHeader(s, i);
      m.child_frame_id = s.child_frame_id;
      SetPose(v, &m.pose.pose);
      SetDiagonal3(s.sigma * s.sigma, 6, &m.pose.covariance);
      SetXyz(v, 7, &m.twist.twist.linear);
      SetXyz(v, 10, &m.twist.twist.angular);
      return rosbag2::ToCdr(m);
    }
    case StreamKind::kPosition: {
      m2::PointStamped m;
      m.header = MakeHeader(s, i);
      SetXyz(v, 0, &m.point);
      return rosbag2::ToCdr(m);
    }
    case StreamKind::kRange: {
      m2::Range m;
      m.header = MakeHeader(s, i);
      m.radiation_type = s.radiation_type;
      m.field_of_view = static_cast<float>(s.field_of_view);
      m.min_range = static_cast<float>(s.min_range);
      m.max_range = static_cast<float>(s.max_range);
      m.range = static_cast<float>(v[0]);
      return rosbag2::ToCdr(m);
    }
    case StreamKind::kVelocity: {
      m2::TwistStamped m;
      m.header = MakeHeader(s, i);
      SetXyz(v, 0, &m.twist.linear);
      return rosbag2::ToCdr(m);
    }
    case StreamKind::kFlag: {
      m2::Bool m;
      m.data = v[0] != 0.0;
      return rosbag2::ToCdr(m);
    }
    case StreamKind::kBias: break;
  }
  return {};
}

}  // namespace

void WriteBag2(const SimData& data, const std::string& folder, const std::string& storage,
               const std::string& compression) {
  constexpr Time kMax = static_cast<Time>(std::numeric_limits<std::int32_t>::max()) * kNanosPerSecond;
  const auto order = BagOrder(data, folder, kMax, "(0, 2^31) s for ROS 2 time");
  rosbag2::McapWriteOptions o;
  o.compression = rosbag2::ParseMcapCompression(compression);
  rosbag2::Bag2Writer bag(folder, storage, o);
  for (const SimStream& s : data.streams)
    if (s.in_bag) bag.AddTopic(s.topic, TypeOf(s.kind), m2::Definition(TypeOf(s.kind)));
  for (const auto& [t, k, i] : order) bag.Write(data.streams[k].topic, t, Serialise(data.streams[k], i));
  bag.Close();
}

}  // namespace kestrel::sim
