// The ROS1 message set of the shared conversion table (ros_common/ros_conversions.hpp):
// roscpp's message classes, decoded from a rosbag::MessageInstance, with their md5sums.
#pragma once

#include <string>
#include <vector>

#include "ros_conversions.hpp"

namespace rosbag {
class MessageInstance;
}

namespace kestrel::rosbag_source {

using ros_common::Decoded;
using ros_common::FromRosTime;
using Conversion = ros_common::Conversion<rosbag::MessageInstance>;

/// Every supported conversion (ros_common::ConversionTable for roscpp's messages).
const std::vector<Conversion>& Conversions();

/// The md5sum of this build's definition of `ros_type`, or "" when the type is not supported.
std::string Md5Of(const std::string& ros_type);

}  // namespace kestrel::rosbag_source
