#include "ros_messages.hpp"

#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/message_instance.h>
#include <sensor_msgs/FluidPressure.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float32.h>
#include <std_msgs/Float64.h>
#include <std_msgs/String.h>

#include <stdexcept>

namespace kestrel::rosbag_source {

namespace {

// The message set for ros_common::ConversionTable.
struct Ros1Messages {
  using Input = rosbag::MessageInstance;
  using Imu = sensor_msgs::Imu;
  using Odometry = nav_msgs::Odometry;
  using PoseStamped = geometry_msgs::PoseStamped;
  using PoseWithCovarianceStamped = geometry_msgs::PoseWithCovarianceStamped;
  using PointStamped = geometry_msgs::PointStamped;
  using TwistStamped = geometry_msgs::TwistStamped;
  using NavSatFix = sensor_msgs::NavSatFix;
  using Range = sensor_msgs::Range;
  using FluidPressure = sensor_msgs::FluidPressure;
  using Bool = std_msgs::Bool;
  using String = std_msgs::String;
  using Float64 = std_msgs::Float64;
  using Float32 = std_msgs::Float32;

  template <class Msg, Decoded (*F)(const Msg&)>
  static Decoded Decode(const Input& m) {
    boost::shared_ptr<Msg> p = m.instantiate<Msg>();
    if (!p)
      throw std::runtime_error("the message is not a " + std::string(ros::message_traits::DataType<Msg>::value()) +
                               " with md5sum " + ros::message_traits::MD5Sum<Msg>::value());
    return F(*p);
  }
  template <class Msg>
  static const char* Version() {
    return ros::message_traits::MD5Sum<Msg>::value();
  }
};

}  // namespace

const std::vector<Conversion>& Conversions() { return ros_common::ConversionTable<Ros1Messages>(); }

std::string Md5Of(const std::string& ros_type) {
  for (const auto& c : Conversions())
    if (c.ros_type == ros_type) return c.version();
  return "";
}

}  // namespace kestrel::rosbag_source
