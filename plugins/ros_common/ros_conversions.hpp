// The ROS message -> Kestrel measurement mapping, shared by the ROS1 ("rosbag")
// and ROS 2 ("rosbag2") data sources.
//
// A conversion is one way of turning a ROS message type into a Kestrel
// measurement type: (ros_type, kestrel_type, field). The table is written once,
// here, as a template over a "message set" M: M names the C++ type of each ROS
// message (roscpp's classes for ROS1, the CDR structs of ros2_messages.hpp for
// ROS 2; both use the ROS field names), how to decode one from the source's
// input, and the message definition's version id (md5sum for ROS1). The value
// semantics (ROS covariance conventions, NavSatFix status, Odometry's child
// frame) are therefore one piece of code for both sources.
//
// A message set M provides:
//   using Input = ...;                         what a source hands to decode()
//   using Imu = ..., Odometry, PoseStamped, PoseWithCovarianceStamped, PointStamped,
//         TwistStamped, NavSatFix, Range, FluidPressure, Bool, String, Float64, Float32;
//   template <class Msg, Decoded (*F)(const Msg&)> static Decoded Decode(const Input&);
//   template <class Msg> static const char* Version();   // "" when not checked
// and the message types' time stamps have (sec, nsec) (ROS1) or (sec, nanosec) (ROS 2).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "kestrel/time.hpp"

namespace kestrel::ros_common {

/// What one message decodes to.
struct Decoded {
  Eigen::VectorXd values;                     ///< the Kestrel type's fields, in order
  std::optional<Eigen::MatrixXd> covariance;  ///< when the message carries one (see ConversionInfo::covariance)
  std::string label;                          ///< type "mode" (and NavSatFix status) only
  std::optional<Time> header_stamp;           ///< header.stamp in ns (types with a header)
  std::string frame_id;                       ///< header.frame_id (types with a header)
};

/// The description of a conversion: everything but the decoder.
struct ConversionInfo {
  std::string ros_type;      ///< ROS1 spelling, "nav_msgs/Odometry" (ROS 2: "nav_msgs/msg/Odometry")
  std::string kestrel_type;  ///< "velocity"
  std::string field;         ///< the message field read, e.g. "twist.twist.linear"
  bool has_header = false;   ///< false: the stamp is always the bag's receive time
  std::string covariance;    ///< what goes into Measurement::covariance ("" when none)
  std::string note;          ///< frame and meaning, for the docs
  /// The frame id names the frame the values are in (a sensor's or the body's,
  /// not the world): it goes to Measurement::frame_id for the engine's check
  /// against the consumer's sensor_frame.
  bool sensor_frame = false;
};

template <class Input>
struct Conversion : ConversionInfo {
  /// Decodes one message; throws (std::exception) on a payload that does not deserialise.
  Decoded (*decode)(const Input&) = nullptr;
  /// The version id of this build's message definition (ROS1: md5sum; "" = not checked).
  const char* (*version)() = nullptr;
};

/// ROS time as int64 nanoseconds, exactly.
inline Time FromRosTime(std::int64_t sec, std::uint32_t nsec) {
  return static_cast<Time>(sec) * kNanosPerSecond + static_cast<Time>(nsec);
}

/// "sensor_msgs/msg/Imu" -> "sensor_msgs/Imu" (ROS 2 type names to the table's spelling).
std::string Ros1TypeName(const std::string& ros_type);
/// "sensor_msgs/Imu" -> "sensor_msgs/msg/Imu".
std::string Ros2TypeName(const std::string& ros_type);

namespace detail {

template <class S>
auto StampOf(const S& s) -> decltype(s.nsec, Time()) {
  return FromRosTime(s.sec, s.nsec);
}
template <class S>
auto StampOf(const S& s) -> decltype(s.nanosec, Time()) {
  return FromRosTime(s.sec, s.nanosec);
}

template <class H>
void SetHeader(const H& h, Decoded* d) {
  d->header_stamp = StampOf(h.stamp);
  d->frame_id = h.frame_id;
}

// ROS convention (sensor_msgs): element 0 = -1 means "not provided"; all zeros means "unknown".
template <class A>
bool CovarianceGiven(const A& c) {
  if (c[0] == -1.0) return false;
  for (double v : c)
    if (v != 0.0) return true;
  return false;
}

template <class A>
Eigen::MatrixXd RowMajor(const A& c, int n) {
  Eigen::MatrixXd m(n, n);
  for (int r = 0; r < n; ++r)
    for (int k = 0; k < n; ++k) m(r, k) = c[static_cast<std::size_t>(r * n + k)];
  return m;
}

inline Eigen::VectorXd Vec3(double x, double y, double z) {
  Eigen::VectorXd v(3);
  v << x, y, z;
  return v;
}

template <class P>
Eigen::VectorXd PoseVec(const P& p) {
  Eigen::VectorXd v(7);
  v << p.position.x, p.position.y, p.position.z, p.orientation.x, p.orientation.y, p.orientation.z,
      p.orientation.w;
  return v;
}

template <class Msg>
Decoded ImuToImu(const Msg& p) {
  Decoded d;
  SetHeader(p.header, &d);
  d.values.resize(6);
  d.values << p.linear_acceleration.x, p.linear_acceleration.y, p.linear_acceleration.z, p.angular_velocity.x,
      p.angular_velocity.y, p.angular_velocity.z;
  if (CovarianceGiven(p.linear_acceleration_covariance) && CovarianceGiven(p.angular_velocity_covariance)) {
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(6, 6);
    c.topLeftCorner(3, 3) = RowMajor(p.linear_acceleration_covariance, 3);
    c.bottomRightCorner(3, 3) = RowMajor(p.angular_velocity_covariance, 3);
    d.covariance = c;
  }
  return d;
}

// The IMU's own attitude estimate, R_W<-imu_frame. orientation_covariance[0] = -1 means the
// device gives no orientation: then the quaternion is zero (the factor skips it).
template <class Msg>
Decoded ImuToOrientation(const Msg& p) {
  Decoded d;
  SetHeader(p.header, &d);
  d.values.resize(4);
  if (p.orientation_covariance[0] == -1.0) {
    d.values.setZero();
    return d;
  }
  d.values << p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w;
  if (CovarianceGiven(p.orientation_covariance)) d.covariance = RowMajor(p.orientation_covariance, 3);
  return d;
}

// A GNSS fix (sensor_msgs/NavSatStatus: -1 no fix, 0 fix, 1 SBAS, 2 GBAS; NavSatFix covariance
// type 0 = unknown). No fix: the position fields are often NaN, so they are zeroed.
template <class Msg>
Decoded NavSatFixToGeodetic(const Msg& p) {
  Decoded d;
  SetHeader(p.header, &d);
  d.values = Vec3(p.latitude, p.longitude, p.altitude);
  switch (p.status.status) {
    case 0: d.label = "fix"; break;
    case 1: d.label = "sbas_fix"; break;
    case 2: d.label = "gbas_fix"; break;
    default: d.label = "no_fix"; d.values.setZero(); return d;
  }
  if (p.position_covariance_type != 0) d.covariance = RowMajor(p.position_covariance, 3);
  return d;
}

template <class Msg>
Decoded PointToPosition(const Msg& p) {
  Decoded d;
  SetHeader(p.header, &d);
  d.values = Vec3(p.point.x, p.point.y, p.point.z);
  return d;
}

template <class Msg>
Decoded PoseToPose(const Msg& p) {
  Decoded d;
  SetHeader(p.header, &d);
  d.values = PoseVec(p.pose);
  return d;
}

template <class Msg>
Decoded PoseToPosition(const Msg& p) {
  Decoded d;
  SetHeader(p.header, &d);
  d.values = Vec3(p.pose.position.x, p.pose.position.y, p.pose.position.z);
  return d;
}

// The pose part of PoseWithCovarianceStamped and Odometry (both carry a PoseWithCovariance):
// the full pose with its 6x6 covariance, or the position with the 3x3 position block.
template <class Msg, bool kPositionOnly>
Decoded PoseWithCovarianceOf(const Msg& p) {
  Decoded d;
  SetHeader(p.header, &d);
  const auto& pc = p.pose;
  if (kPositionOnly) {
    d.values = Vec3(pc.pose.position.x, pc.pose.position.y, pc.pose.position.z);
    if (CovarianceGiven(pc.covariance)) d.covariance = RowMajor(pc.covariance, 6).topLeftCorner(3, 3);
  } else {
    d.values = PoseVec(pc.pose);
    if (CovarianceGiven(pc.covariance)) d.covariance = RowMajor(pc.covariance, 6);
  }
  return d;
}

template <class Msg>
Decoded OdomToVelocity(const Msg& p) {
  Decoded d;
  SetHeader(p.header, &d);
  d.frame_id = p.child_frame_id;  // the twist is expressed in the child (body) frame
  d.values = Vec3(p.twist.twist.linear.x, p.twist.twist.linear.y, p.twist.twist.linear.z);
  if (CovarianceGiven(p.twist.covariance)) d.covariance = RowMajor(p.twist.covariance, 6).topLeftCorner(3, 3);
  return d;
}

template <class Msg>
Decoded TwistToVelocity(const Msg& p) {
  Decoded d;
  SetHeader(p.header, &d);
  d.values = Vec3(p.twist.linear.x, p.twist.linear.y, p.twist.linear.z);
  return d;
}

template <class Msg>
Decoded RangeToRange(const Msg& p) {
  Decoded d;
  SetHeader(p.header, &d);
  d.values.resize(1);
  d.values << static_cast<double>(p.range);
  return d;
}

// sensor_msgs/FluidPressure: the pressure in Pa; variance 0 = unknown.
template <class Msg>
Decoded FluidPressureToScalar(const Msg& p) {
  Decoded d;
  SetHeader(p.header, &d);
  d.values.resize(1);
  d.values << p.fluid_pressure;
  if (p.variance > 0) d.covariance = Eigen::MatrixXd::Constant(1, 1, p.variance);
  return d;
}

template <class Msg>
Decoded BoolToFlag(const Msg& p) {
  Decoded d;
  d.values.resize(1);
  d.values << (p.data ? 1.0 : 0.0);
  return d;
}

template <class Msg>
Decoded StringToMode(const Msg& p) {
  Decoded d;
  d.values.resize(0);
  d.label = p.data;
  return d;
}

template <class Msg>
Decoded ScalarOf(const Msg& p) {
  Decoded d;
  d.values.resize(1);
  d.values << static_cast<double>(p.data);
  return d;
}

}  // namespace detail

/// Every supported conversion for the message set M; the first of a (ros_type, kestrel_type)
/// pair is its default field.
template <class M>
const std::vector<Conversion<typename M::Input>>& ConversionTable() {
  using namespace detail;
  using C = Conversion<typename M::Input>;
  using Imu = typename M::Imu;
  using Odometry = typename M::Odometry;
  using PoseStamped = typename M::PoseStamped;
  using PoseCov = typename M::PoseWithCovarianceStamped;
  auto entry = [](ConversionInfo info, auto decode, auto version) {
    C c;
    static_cast<ConversionInfo&>(c) = std::move(info);
    c.decode = decode;
    c.version = version;
    return c;
  };
  static const std::vector<C> table = {
      entry({"sensor_msgs/Imu", "imu", "linear_acceleration+angular_velocity", true,
             "6x6, block-diagonal of the two 3x3 covariances (only when both are given)",
             "IMU frame (header.frame_id)", true},
            &M::template Decode<Imu, &ImuToImu<Imu>>, &M::template Version<Imu>),
      entry({"sensor_msgs/Imu", "orientation", "orientation", true,
             "3x3 orientation_covariance (orientation_covariance[0] = -1: no orientation, the quaternion is zeroed)",
             "R_W<-IMU frame (header.frame_id) of the device's own filter", true},
            &M::template Decode<Imu, &ImuToOrientation<Imu>>, &M::template Version<Imu>),
      entry({"sensor_msgs/NavSatFix", "geodetic", "latitude+longitude+altitude", true,
             "3x3 position_covariance (east, north, up), unless its type is unknown",
             "the antenna (header.frame_id); status in the label (no_fix: the fields are zeroed)", false},
            &M::template Decode<typename M::NavSatFix, &NavSatFixToGeodetic<typename M::NavSatFix>>,
            &M::template Version<typename M::NavSatFix>),
      entry({"geometry_msgs/PointStamped", "position", "point", true, "", "header.frame_id is the world frame", false},
            &M::template Decode<typename M::PointStamped, &PointToPosition<typename M::PointStamped>>,
            &M::template Version<typename M::PointStamped>),
      entry({"geometry_msgs/PoseStamped", "pose", "pose", true, "", "header.frame_id is the world frame", false},
            &M::template Decode<PoseStamped, &PoseToPose<PoseStamped>>, &M::template Version<PoseStamped>),
      entry({"geometry_msgs/PoseStamped", "position", "pose.position", true, "", "header.frame_id is the world frame",
             false},
            &M::template Decode<PoseStamped, &PoseToPosition<PoseStamped>>, &M::template Version<PoseStamped>),
      entry({"geometry_msgs/PoseWithCovarianceStamped", "pose", "pose.pose", true,
             "6x6 of (x, y, z, rotation about x, y, z), as in the message", "header.frame_id is the world frame", false},
            &M::template Decode<PoseCov, &PoseWithCovarianceOf<PoseCov, false>>, &M::template Version<PoseCov>),
      entry({"geometry_msgs/PoseWithCovarianceStamped", "position", "pose.pose.position", true, "3x3 position block",
             "header.frame_id is the world frame", false},
            &M::template Decode<PoseCov, &PoseWithCovarianceOf<PoseCov, true>>, &M::template Version<PoseCov>),
      entry({"nav_msgs/Odometry", "pose", "pose.pose", true,
             "6x6 of (x, y, z, rotation about x, y, z), as in the message", "header.frame_id (e.g. `odom`)", false},
            &M::template Decode<Odometry, &PoseWithCovarianceOf<Odometry, false>>, &M::template Version<Odometry>),
      entry({"nav_msgs/Odometry", "position", "pose.pose.position", true, "3x3 position block",
             "header.frame_id (e.g. `odom`)", false},
            &M::template Decode<Odometry, &PoseWithCovarianceOf<Odometry, true>>, &M::template Version<Odometry>),
      entry({"nav_msgs/Odometry", "velocity", "twist.twist.linear", true, "3x3 linear block of the twist covariance",
             "**child (body) frame** (child_frame_id, e.g. `base_link`): use `frame: body` in the velocity factor",
             true},
            &M::template Decode<Odometry, &OdomToVelocity<Odometry>>, &M::template Version<Odometry>),
      entry({"geometry_msgs/TwistStamped", "velocity", "twist.linear", true, "", "header.frame_id", false},
            &M::template Decode<typename M::TwistStamped, &TwistToVelocity<typename M::TwistStamped>>,
            &M::template Version<typename M::TwistStamped>),
      entry({"sensor_msgs/Range", "range", "range", true, "", "sensor frame; min_range/max_range are not applied",
             false},
            &M::template Decode<typename M::Range, &RangeToRange<typename M::Range>>,
            &M::template Version<typename M::Range>),
      entry({"sensor_msgs/FluidPressure", "scalar", "fluid_pressure", true, "1x1 variance (0 = unknown: none)",
             "pressure in Pa (a barometer: convert to height before an altimeter factor)", false},
            &M::template Decode<typename M::FluidPressure, &FluidPressureToScalar<typename M::FluidPressure>>,
            &M::template Version<typename M::FluidPressure>),
      entry({"std_msgs/Bool", "flag", "data", false, "", "no header: stamped with the receive time", false},
            &M::template Decode<typename M::Bool, &BoolToFlag<typename M::Bool>>,
            &M::template Version<typename M::Bool>),
      entry({"std_msgs/String", "mode", "data", false, "",
             "no header: stamped with the receive time; the text is the label", false},
            &M::template Decode<typename M::String, &StringToMode<typename M::String>>,
            &M::template Version<typename M::String>),
      entry({"std_msgs/Float64", "scalar", "data", false, "", "no header: stamped with the receive time", false},
            &M::template Decode<typename M::Float64, &ScalarOf<typename M::Float64>>,
            &M::template Version<typename M::Float64>),
      entry({"std_msgs/Float32", "scalar", "data", false, "", "no header: stamped with the receive time", false},
            &M::template Decode<typename M::Float32, &ScalarOf<typename M::Float32>>,
            &M::template Version<typename M::Float32>),
  };
  return table;
}

/// The descriptions of a table, for the functions below.
template <class C>
std::vector<const ConversionInfo*> Infos(const std::vector<C>& table) {
  std::vector<const ConversionInfo*> out;
  for (const auto& c : table) out.push_back(&c);
  return out;
}

/// The conversion for `ros_type` (table spelling) -> `kestrel_type` reading `field` ("" = the
/// default field); nullptr when there is none.
const ConversionInfo* FindConversion(const std::vector<const ConversionInfo*>& table, const std::string& ros_type,
                                     const std::string& kestrel_type, const std::string& field);
/// Kestrel types `ros_type` can produce (empty when the ROS type is not supported).
std::vector<std::string> ProducibleTypes(const std::vector<const ConversionInfo*>& table, const std::string& ros_type);
/// Fields `ros_type` offers for `kestrel_type`.
std::vector<std::string> FieldsFor(const std::vector<const ConversionInfo*>& table, const std::string& ros_type,
                                   const std::string& kestrel_type);
/// Every supported ROS type, in table order, without repeats; `ros2` spells them pkg/msg/Name.
std::vector<std::string> SupportedRosTypes(const std::vector<const ConversionInfo*>& table, bool ros2 = false);
/// The Markdown table of conversions, for a plugin description; `ros2` spells types pkg/msg/Name.
std::string ConversionTableMarkdown(const std::vector<const ConversionInfo*>& table, bool ros2 = false);

}  // namespace kestrel::ros_common
