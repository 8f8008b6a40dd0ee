#include "ros_messages.hpp"

#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/message_instance.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float32.h>
#include <std_msgs/Float64.h>
#include <std_msgs/String.h>

#include <boost/array.hpp>
#include <stdexcept>

namespace kestrel::rosbag_source {

namespace {

template <class T>
boost::shared_ptr<T> Instantiate(const rosbag::MessageInstance& m) {
  boost::shared_ptr<T> p = m.instantiate<T>();
  if (!p)
    throw std::runtime_error("the message is not a " + std::string(ros::message_traits::DataType<T>::value()) +
                             " with md5sum " + ros::message_traits::MD5Sum<T>::value());
  return p;
}

template <class T>
const char* Md5() {
  return ros::message_traits::MD5Sum<T>::value();
}

void SetHeader(const std_msgs::Header& h, Decoded* d) {
  d->header_stamp = FromRosTime(h.stamp.sec, h.stamp.nsec);
  d->frame_id = h.frame_id;
}

// ROS convention (sensor_msgs): element 0 = -1 means "not provided"; all zeros means "unknown".
template <std::size_t N>
bool CovarianceGiven(const boost::array<double, N>& c) {
  if (c[0] == -1.0) return false;
  for (double v : c)
    if (v != 0.0) return true;
  return false;
}

template <std::size_t N>
Eigen::MatrixXd RowMajor(const boost::array<double, N>& c, int n) {
  Eigen::MatrixXd m(n, n);
  for (int r = 0; r < n; ++r)
    for (int k = 0; k < n; ++k) m(r, k) = c[static_cast<std::size_t>(r * n + k)];
  return m;
}

Eigen::VectorXd Vec3(double x, double y, double z) {
  Eigen::VectorXd v(3);
  v << x, y, z;
  return v;
}

Eigen::VectorXd PoseVec(const geometry_msgs::Pose& p) {
  Eigen::VectorXd v(7);
  v << p.position.x, p.position.y, p.position.z, p.orientation.x, p.orientation.y, p.orientation.z,
      p.orientation.w;
  return v;
}

Decoded ImuToImu(const rosbag::MessageInstance& m) {
  auto p = Instantiate<sensor_msgs::Imu>(m);
  Decoded d;
  SetHeader(p->header, &d);
  d.values.resize(6);
  d.values << p->linear_acceleration.x, p->linear_acceleration.y, p->linear_acceleration.z, p->angular_velocity.x,
      p->angular_velocity.y, p->angular_velocity.z;
  if (CovarianceGiven(p->linear_acceleration_covariance) && CovarianceGiven(p->angular_velocity_covariance)) {
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(6, 6);
    c.topLeftCorner(3, 3) = RowMajor(p->linear_acceleration_covariance, 3);
    c.bottomRightCorner(3, 3) = RowMajor(p->angular_velocity_covariance, 3);
    d.covariance = c;
  }
  return d;
}

// The IMU's own attitude estimate, R_W<-imu_frame. ROS: orientation_covariance[0] = -1 means the
// device gives no orientation: then the quaternion is zero (the factor skips it).
Decoded ImuToOrientation(const rosbag::MessageInstance& m) {
  auto p = Instantiate<sensor_msgs::Imu>(m);
  Decoded d;
  SetHeader(p->header, &d);
  d.values.resize(4);
  if (p->orientation_covariance[0] == -1.0) {
    d.values.setZero();
    return d;
  }
  d.values << p->orientation.x, p->orientation.y, p->orientation.z, p->orientation.w;
  if (CovarianceGiven(p->orientation_covariance)) d.covariance = RowMajor(p->orientation_covariance, 3);
  return d;
}

// A GNSS fix. No fix: the position fields are often NaN, so they are zeroed and the status says why.
Decoded NavSatFixToGeodetic(const rosbag::MessageInstance& m) {
  auto p = Instantiate<sensor_msgs::NavSatFix>(m);
  Decoded d;
  SetHeader(p->header, &d);
  d.values = Vec3(p->latitude, p->longitude, p->altitude);
  switch (p->status.status) {
    case sensor_msgs::NavSatStatus::STATUS_FIX: d.label = "fix"; break;
    case sensor_msgs::NavSatStatus::STATUS_SBAS_FIX: d.label = "sbas_fix"; break;
    case sensor_msgs::NavSatStatus::STATUS_GBAS_FIX: d.label = "gbas_fix"; break;
    default: d.label = "no_fix"; d.values.setZero(); return d;
  }
  if (p->position_covariance_type != sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN)
    d.covariance = RowMajor(p->position_covariance, 3);
  return d;
}

Decoded PointToPosition(const rosbag::MessageInstance& m) {
  auto p = Instantiate<geometry_msgs::PointStamped>(m);
  Decoded d;
  SetHeader(p->header, &d);
  d.values = Vec3(p->point.x, p->point.y, p->point.z);
  return d;
}

Decoded PoseToPose(const rosbag::MessageInstance& m) {
  auto p = Instantiate<geometry_msgs::PoseStamped>(m);
  Decoded d;
  SetHeader(p->header, &d);
  d.values = PoseVec(p->pose);
  return d;
}

Decoded PoseToPosition(const rosbag::MessageInstance& m) {
  auto p = Instantiate<geometry_msgs::PoseStamped>(m);
  Decoded d;
  SetHeader(p->header, &d);
  d.values = Vec3(p->pose.position.x, p->pose.position.y, p->pose.position.z);
  return d;
}

// The pose part of PoseWithCovarianceStamped and Odometry (both carry a
// geometry_msgs/PoseWithCovariance): the full pose with its 6x6 covariance, or
// the position with the 3x3 position block.
void FromPoseWithCovariance(const geometry_msgs::PoseWithCovariance& pc, bool position_only, Decoded* d) {
  if (position_only) {
    d->values = Vec3(pc.pose.position.x, pc.pose.position.y, pc.pose.position.z);
    if (CovarianceGiven(pc.covariance)) d->covariance = RowMajor(pc.covariance, 6).topLeftCorner(3, 3);
  } else {
    d->values = PoseVec(pc.pose);
    if (CovarianceGiven(pc.covariance)) d->covariance = RowMajor(pc.covariance, 6);
  }
}

template <typename Msg>
Decoded PoseWithCovarianceOf(const rosbag::MessageInstance& m, bool position_only) {
  auto p = Instantiate<Msg>(m);
  Decoded d;
  SetHeader(p->header, &d);
  FromPoseWithCovariance(p->pose, position_only, &d);
  return d;
}

Decoded PoseCovToPose(const rosbag::MessageInstance& m) {
  return PoseWithCovarianceOf<geometry_msgs::PoseWithCovarianceStamped>(m, false);
}
Decoded PoseCovToPosition(const rosbag::MessageInstance& m) {
  return PoseWithCovarianceOf<geometry_msgs::PoseWithCovarianceStamped>(m, true);
}
Decoded OdomToPose(const rosbag::MessageInstance& m) { return PoseWithCovarianceOf<nav_msgs::Odometry>(m, false); }
Decoded OdomToPosition(const rosbag::MessageInstance& m) { return PoseWithCovarianceOf<nav_msgs::Odometry>(m, true); }

Decoded OdomToVelocity(const rosbag::MessageInstance& m) {
  auto p = Instantiate<nav_msgs::Odometry>(m);
  Decoded d;
  SetHeader(p->header, &d);
  d.frame_id = p->child_frame_id;  // the twist is expressed in the child (body) frame
  d.values = Vec3(p->twist.twist.linear.x, p->twist.twist.linear.y, p->twist.twist.linear.z);
  if (CovarianceGiven(p->twist.covariance)) d.covariance = RowMajor(p->twist.covariance, 6).topLeftCorner(3, 3);
  return d;
}

Decoded TwistToVelocity(const rosbag::MessageInstance& m) {
  auto p = Instantiate<geometry_msgs::TwistStamped>(m);
  Decoded d;
  SetHeader(p->header, &d);
  d.values = Vec3(p->twist.linear.x, p->twist.linear.y, p->twist.linear.z);
  return d;
}

Decoded RangeToRange(const rosbag::MessageInstance& m) {
  auto p = Instantiate<sensor_msgs::Range>(m);
  Decoded d;
  SetHeader(p->header, &d);
  d.values.resize(1);
  d.values << static_cast<double>(p->range);
  return d;
}

Decoded BoolToFlag(const rosbag::MessageInstance& m) {
  auto p = Instantiate<std_msgs::Bool>(m);
  Decoded d;
  d.values.resize(1);
  d.values << (p->data ? 1.0 : 0.0);
  return d;
}

Decoded StringToMode(const rosbag::MessageInstance& m) {
  auto p = Instantiate<std_msgs::String>(m);
  Decoded d;
  d.values.resize(0);
  d.label = p->data;
  return d;
}

Decoded Float64ToScalar(const rosbag::MessageInstance& m) {
  auto p = Instantiate<std_msgs::Float64>(m);
  Decoded d;
  d.values.resize(1);
  d.values << p->data;
  return d;
}

Decoded Float32ToScalar(const rosbag::MessageInstance& m) {
  auto p = Instantiate<std_msgs::Float32>(m);
  Decoded d;
  d.values.resize(1);
  d.values << static_cast<double>(p->data);
  return d;
}

}  // namespace

const std::vector<Conversion>& Conversions() {
  static const std::vector<Conversion> table = {
      {"sensor_msgs/Imu", "imu", "linear_acceleration+angular_velocity", true,
       "6x6, block-diagonal of the two 3x3 covariances (only when both are given)",
       "IMU frame (header.frame_id)", &ImuToImu, &Md5<sensor_msgs::Imu>, true},
      {"sensor_msgs/Imu", "orientation", "orientation", true,
       "3x3 orientation_covariance (orientation_covariance[0] = -1: no orientation, the quaternion is zeroed)",
       "R_W<-IMU frame (header.frame_id) of the device's own filter", &ImuToOrientation, &Md5<sensor_msgs::Imu>, true},
      {"sensor_msgs/NavSatFix", "geodetic", "latitude+longitude+altitude", true,
       "3x3 position_covariance (east, north, up), unless its type is unknown",
       "the antenna (header.frame_id); status in the label (no_fix: the fields are zeroed)", &NavSatFixToGeodetic,
       &Md5<sensor_msgs::NavSatFix>},
      {"geometry_msgs/PointStamped", "position", "point", true, "", "header.frame_id is the world frame",
       &PointToPosition, &Md5<geometry_msgs::PointStamped>},
      {"geometry_msgs/PoseStamped", "pose", "pose", true, "", "header.frame_id is the world frame",
       &PoseToPose, &Md5<geometry_msgs::PoseStamped>},
      {"geometry_msgs/PoseStamped", "position", "pose.position", true, "", "header.frame_id is the world frame",
       &PoseToPosition, &Md5<geometry_msgs::PoseStamped>},
      {"geometry_msgs/PoseWithCovarianceStamped", "pose", "pose.pose", true,
       "6x6 of (x, y, z, rotation about x, y, z), as in the message", "header.frame_id is the world frame",
       &PoseCovToPose, &Md5<geometry_msgs::PoseWithCovarianceStamped>},
      {"geometry_msgs/PoseWithCovarianceStamped", "position", "pose.pose.position", true,
       "3x3 position block", "header.frame_id is the world frame", &PoseCovToPosition,
       &Md5<geometry_msgs::PoseWithCovarianceStamped>},
      {"nav_msgs/Odometry", "pose", "pose.pose", true,
       "6x6 of (x, y, z, rotation about x, y, z), as in the message", "header.frame_id (e.g. `odom`)",
       &OdomToPose, &Md5<nav_msgs::Odometry>},
      {"nav_msgs/Odometry", "position", "pose.pose.position", true, "3x3 position block",
       "header.frame_id (e.g. `odom`)", &OdomToPosition, &Md5<nav_msgs::Odometry>},
      {"nav_msgs/Odometry", "velocity", "twist.twist.linear", true, "3x3 linear block of the twist covariance",
       "**child (body) frame** (child_frame_id, e.g. `base_link`): use `frame: body` in the velocity factor",
       &OdomToVelocity, &Md5<nav_msgs::Odometry>, true},
      {"geometry_msgs/TwistStamped", "velocity", "twist.linear", true, "", "header.frame_id",
       &TwistToVelocity, &Md5<geometry_msgs::TwistStamped>},
      {"sensor_msgs/Range", "range", "range", true, "", "sensor frame; min_range/max_range are not applied",
       &RangeToRange, &Md5<sensor_msgs::Range>},
      {"std_msgs/Bool", "flag", "data", false, "", "no header: stamped with the receive time", &BoolToFlag,
       &Md5<std_msgs::Bool>},
      {"std_msgs/String", "mode", "data", false, "", "no header: stamped with the receive time; the text is the label",
       &StringToMode, &Md5<std_msgs::String>},
      {"std_msgs/Float64", "scalar", "data", false, "", "no header: stamped with the receive time",
       &Float64ToScalar, &Md5<std_msgs::Float64>},
      {"std_msgs/Float32", "scalar", "data", false, "", "no header: stamped with the receive time",
       &Float32ToScalar, &Md5<std_msgs::Float32>},
  };
  return table;
}

const Conversion* FindConversion(const std::string& ros_type, const std::string& kestrel_type,
                                 const std::string& field) {
  for (const auto& c : Conversions())
    if (c.ros_type == ros_type && c.kestrel_type == kestrel_type && (field.empty() || c.field == field)) return &c;
  return nullptr;
}

std::vector<std::string> ProducibleTypes(const std::string& ros_type) {
  std::vector<std::string> out;
  for (const auto& c : Conversions())
    if (c.ros_type == ros_type && (out.empty() || out.back() != c.kestrel_type)) out.push_back(c.kestrel_type);
  return out;
}

std::vector<std::string> FieldsFor(const std::string& ros_type, const std::string& kestrel_type) {
  std::vector<std::string> out;
  for (const auto& c : Conversions())
    if (c.ros_type == ros_type && c.kestrel_type == kestrel_type) out.push_back(c.field);
  return out;
}

std::vector<std::string> SupportedRosTypes() {
  std::vector<std::string> out;
  for (const auto& c : Conversions())
    if (out.empty() || out.back() != c.ros_type) out.push_back(c.ros_type);
  return out;
}

std::string RefusedReason(const std::string& /*ros_type*/) { return ""; }

std::string ConversionTableMarkdown() {
  std::string s =
      "| ROS type | Kestrel type | field (`field:`) | stamp | covariance | frame |\n"
      "|---|---|---|---|---|---|\n";
  for (const auto& c : Conversions()) {
    s += "| `" + c.ros_type + "` | `" + c.kestrel_type + "` | `" + c.field + "` | " +
         (c.has_header ? "header or receive" : "receive") + " | " + (c.covariance.empty() ? "none" : c.covariance) +
         " | " + c.note + " |\n";
  }
  return s;
}

}  // namespace kestrel::rosbag_source
