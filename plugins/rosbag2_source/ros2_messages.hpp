// The ROS 2 (Humble and later) standard messages that the rosbag2 source reads and the
// simulator writes, as plain structs with the ROS field names, and their CDR layout:
// `Fields(a, msg)` visits the fields in declaration order for CdrReader and CdrWriter.
// Ros2Messages is this message set for the shared conversion table (ros_conversions.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "cdr.hpp"
#include "ros_conversions.hpp"

namespace kestrel::rosbag2::msg {

struct Time {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
};
struct Header {
  Time stamp;
  std::string frame_id;
};
struct Vector3 {
  double x = 0, y = 0, z = 0;
};
using Point = Vector3;
struct Quaternion {
  double x = 0, y = 0, z = 0, w = 1;
};
struct Pose {
  Point position;
  Quaternion orientation;
};
struct PoseWithCovariance {
  Pose pose;
  std::array<double, 36> covariance{};
};
struct Twist {
  Vector3 linear, angular;
};
struct TwistWithCovariance {
  Twist twist;
  std::array<double, 36> covariance{};
};
struct Imu {
  Header header;
  Quaternion orientation;
  std::array<double, 9> orientation_covariance{};
  Vector3 angular_velocity;
  std::array<double, 9> angular_velocity_covariance{};
  Vector3 linear_acceleration;
  std::array<double, 9> linear_acceleration_covariance{};
};
struct Odometry {
  Header header;
  std::string child_frame_id;
  PoseWithCovariance pose;
  TwistWithCovariance twist;
};
struct PoseStamped {
  Header header;
  Pose pose;
};
struct PoseWithCovarianceStamped {
  Header header;
  PoseWithCovariance pose;
};
struct PointStamped {
  Header header;
  Point point;
};
struct TwistStamped {
  Header header;
  Twist twist;
};
struct NavSatStatus {
  std::int8_t status = 0;
  std::uint16_t service = 0;
};
struct NavSatFix {
  Header header;
  NavSatStatus status;
  double latitude = 0, longitude = 0, altitude = 0;
  std::array<double, 9> position_covariance{};
  std::uint8_t position_covariance_type = 0;
};
struct Range {
  Header header;
  std::uint8_t radiation_type = 0;
  float field_of_view = 0, min_range = 0, max_range = 0, range = 0;
};
struct FluidPressure {
  Header header;
  double fluid_pressure = 0, variance = 0;
};
struct Bool {
  bool data = false;
};
struct String {
  std::string data;
};
struct Float64 {
  double data = 0;
};
struct Float32 {
  float data = 0;
};

template <class A> void Fields(A& a, Time& m) { a(m.sec); a(m.nanosec); }
template <class A> void Fields(A& a, Header& m) { a(m.stamp); a(m.frame_id); }
template <class A> void Fields(A& a, Vector3& m) { a(m.x); a(m.y); a(m.z); }
template <class A> void Fields(A& a, Quaternion& m) { a(m.x); a(m.y); a(m.z); a(m.w); }
template <class A> void Fields(A& a, Pose& m) { a(m.position); a(m.orientation); }
template <class A> void Fields(A& a, PoseWithCovariance& m) { a(m.pose); a(m.covariance); }
template <class A> void Fields(A& a, Twist& m) { a(m.linear); a(m.angular); }
template <class A> void Fields(A& a, TwistWithCovariance& m) { a(m.twist); a(m.covariance); }
template <class A> void Fields(A& a, Imu& m) {
  a(m.header); a(m.orientation); a(m.orientation_covariance); a(m.angular_velocity);
  a(m.angular_velocity_covariance); a(m.linear_acceleration); a(m.linear_acceleration_covariance);
}
template <class A> void Fields(A& a, Odometry& m) { a(m.header); a(m.child_frame_id); a(m.pose); a(m.twist); }
template <class A> void Fields(A& a, PoseStamped& m) { a(m.header); a(m.pose); }
template <class A> void Fields(A& a, PoseWithCovarianceStamped& m) { a(m.header); a(m.pose); }
template <class A> void Fields(A& a, PointStamped& m) { a(m.header); a(m.point); }
template <class A> void Fields(A& a, TwistStamped& m) { a(m.header); a(m.twist); }
template <class A> void Fields(A& a, NavSatStatus& m) { a(m.status); a(m.service); }
template <class A> void Fields(A& a, NavSatFix& m) {
  a(m.header); a(m.status); a(m.latitude); a(m.longitude); a(m.altitude); a(m.position_covariance);
  a(m.position_covariance_type);
}
template <class A> void Fields(A& a, Range& m) {
  a(m.header); a(m.radiation_type); a(m.field_of_view); a(m.min_range); a(m.max_range); a(m.range);
}
template <class A> void Fields(A& a, FluidPressure& m) { a(m.header); a(m.fluid_pressure); a(m.variance); }
template <class A> void Fields(A& a, Bool& m) { a(m.data); }
template <class A> void Fields(A& a, String& m) { a(m.data); }
template <class A> void Fields(A& a, Float64& m) { a(m.data); }
template <class A> void Fields(A& a, Float32& m) { a(m.data); }

/// The ROS 2 type name of each struct ("sensor_msgs/msg/Imu").
template <class T> const char* TypeName();

/// The message definition as rosbag2 stores it in an MCAP schema (encoding ros2msg): the
/// type's .msg text, then each dependency after a line of 80 '=' and "MSG: pkg/msg/Name".
/// "" for a type this file does not define.
std::string Definition(const std::string& ros2_type);

}  // namespace kestrel::rosbag2::msg

namespace kestrel::rosbag2 {

/// A message as the storage holds it: CDR bytes (with the encapsulation header).
struct CdrBytes {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

/// The message set of ros_common::ConversionTable for ROS 2 bags.
struct Ros2Messages {
  using Input = CdrBytes;
  using Imu = msg::Imu;
  using Odometry = msg::Odometry;
  using PoseStamped = msg::PoseStamped;
  using PoseWithCovarianceStamped = msg::PoseWithCovarianceStamped;
  using PointStamped = msg::PointStamped;
  using TwistStamped = msg::TwistStamped;
  using NavSatFix = msg::NavSatFix;
  using Range = msg::Range;
  using FluidPressure = msg::FluidPressure;
  using Bool = msg::Bool;
  using String = msg::String;
  using Float64 = msg::Float64;
  using Float32 = msg::Float32;

  template <class Msg, ros_common::Decoded (*F)(const Msg&)>
  static ros_common::Decoded Decode(const Input& in) {
    return F(FromCdr<Msg>(in.data, in.size));
  }
  template <class Msg>
  static const char* Version() {
    return "";  // Humble's bags carry no definition hash
  }
};

using Conversion = ros_common::Conversion<CdrBytes>;
const std::vector<Conversion>& Conversions();

}  // namespace kestrel::rosbag2
