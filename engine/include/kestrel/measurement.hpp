// A measurement as every data source delivers it and every plugin receives it.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "kestrel/time.hpp"

namespace kestrel {

/// One sample of one topic.
///
/// `values` is laid out as the fields of the measurement type named by `type`
/// (see measurement_types.hpp); e.g. type "imu" is (ax, ay, az, wx, wy, wz) in
/// m/s^2 and rad/s, body frame.
struct Measurement {
  Time stamp = 0;           ///< ns, the sensor's own time
  std::string topic;        ///< e.g. "/uav/imu"
  std::string type;         ///< a registered measurement type, e.g. "imu"
  Eigen::VectorXd values;   ///< the type's fields, in order
  std::optional<Eigen::MatrixXd> covariance;  ///< of `values`, when the source has it
  std::string label;        ///< text-valued types only (type "mode": the mode string)
  std::string origin;       ///< where it came from, for messages: "imu.csv:42"
  /// The sensor frame the values are in, when the source knows it (a ROS
  /// message's header.frame_id for sensor-frame types); "" otherwise. The
  /// engine checks it against the consumer's `sensor_frame:`.
  std::string frame_id;
  /// Which of several sensors, anchors or links of one topic the sample comes
  /// from (a CSV topic's `id_column`, e.g. the UWB anchor of a range); "" when
  /// the topic has one. Factors that key a table by it (uwb_range `anchors:`)
  /// say so in their documentation.
  std::string id;
};

/// A standard measurement type: a name and the ordered field names of its value
/// vector. Sources and plugins agree on these; the engine checks that a
/// plugin's topic carries a type the plugin accepts.
struct MeasurementType {
  std::string name;
  std::vector<std::string> fields;
  std::string doc;          ///< units and frame
  std::string label_field;  ///< name of the text field ("" when the type has none)
};

/// Every type Kestrel defines (imu, position, pose, orientation, velocity, range, scalar, flag, mode).
const std::vector<MeasurementType>& MeasurementTypes();

/// nullptr when `name` is not a registered type.
const MeasurementType* FindMeasurementType(const std::string& name);

}  // namespace kestrel
