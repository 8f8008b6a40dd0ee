// Conversion of ROS1 messages (as stored in a bag) to Kestrel measurements.
//
// A Conversion is one way of turning a ROS message type into a Kestrel
// measurement type: (ros_type, kestrel_type, field). The table is the single
// source of the plugin's type mapping: the constructor checks the pipeline
// against it and the plugin description prints it.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "kestrel/time.hpp"

namespace rosbag {
class MessageInstance;
}

namespace kestrel::rosbag_source {

/// What one message decodes to.
struct Decoded {
  Eigen::VectorXd values;                     ///< the Kestrel type's fields, in order
  std::optional<Eigen::MatrixXd> covariance;  ///< when the message carries one (see Conversion::covariance)
  std::string label;                          ///< type "mode" only
  std::optional<Time> header_stamp;           ///< header.stamp in ns (types with a header)
  std::string frame_id;                       ///< header.frame_id (types with a header)
};

struct Conversion {
  std::string ros_type;      ///< "nav_msgs/Odometry"
  std::string kestrel_type;  ///< "velocity"
  std::string field;         ///< the message field read, e.g. "twist.twist.linear"
  bool has_header = false;   ///< false: the stamp is always the bag's receive time
  std::string covariance;    ///< what goes into Measurement::covariance ("" when none)
  std::string note;          ///< frame and meaning, for the docs
  /// Decodes one message; throws (a ROS exception) on a payload that does not deserialise.
  Decoded (*decode)(const rosbag::MessageInstance&) = nullptr;
  /// md5sum of this build's message definition, compared with the bag's connection.
  const char* (*md5sum)() = nullptr;
  /// The frame id names the frame the values are in (a sensor's or the body's,
  /// not the world): it goes to Measurement::frame_id for the engine's check
  /// against the consumer's sensor_frame.
  bool sensor_frame = false;
};

/// Every supported conversion; the first of a (ros_type, kestrel_type) pair is its default field.
const std::vector<Conversion>& Conversions();

/// The conversion for `ros_type` -> `kestrel_type` reading `field` ("" = the default field);
/// nullptr when there is none.
const Conversion* FindConversion(const std::string& ros_type, const std::string& kestrel_type,
                                 const std::string& field);

/// Kestrel types `ros_type` can produce (empty when the ROS type is not supported).
std::vector<std::string> ProducibleTypes(const std::string& ros_type);

/// Fields `ros_type` offers for `kestrel_type`.
std::vector<std::string> FieldsFor(const std::string& ros_type, const std::string& kestrel_type);

/// Every supported ROS type, in table order, without repeats.
std::vector<std::string> SupportedRosTypes();

/// Why a known ROS type is refused (e.g. sensor_msgs/NavSatFix), or "" when it is not.
std::string RefusedReason(const std::string& ros_type);

/// ROS time (sec, nsec) as int64 nanoseconds, exactly.
inline Time FromRosTime(std::uint32_t sec, std::uint32_t nsec) {
  return static_cast<Time>(sec) * kNanosPerSecond + static_cast<Time>(nsec);
}

/// The Markdown table of Conversions(), for the plugin description.
std::string ConversionTableMarkdown();

}  // namespace kestrel::rosbag_source
