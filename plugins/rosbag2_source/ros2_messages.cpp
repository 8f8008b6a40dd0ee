#include "ros2_messages.hpp"

#include <map>
#include <vector>

namespace kestrel::rosbag2 {

namespace msg {

template <> const char* TypeName<Imu>() { return "sensor_msgs/msg/Imu"; }
template <> const char* TypeName<Odometry>() { return "nav_msgs/msg/Odometry"; }
template <> const char* TypeName<PoseStamped>() { return "geometry_msgs/msg/PoseStamped"; }
template <> const char* TypeName<PoseWithCovarianceStamped>() { return "geometry_msgs/msg/PoseWithCovarianceStamped"; }
template <> const char* TypeName<PointStamped>() { return "geometry_msgs/msg/PointStamped"; }
template <> const char* TypeName<TwistStamped>() { return "geometry_msgs/msg/TwistStamped"; }
template <> const char* TypeName<NavSatFix>() { return "sensor_msgs/msg/NavSatFix"; }
template <> const char* TypeName<Range>() { return "sensor_msgs/msg/Range"; }
template <> const char* TypeName<FluidPressure>() { return "sensor_msgs/msg/FluidPressure"; }
template <> const char* TypeName<Bool>() { return "std_msgs/msg/Bool"; }
template <> const char* TypeName<String>() { return "std_msgs/msg/String"; }
template <> const char* TypeName<Float64>() { return "std_msgs/msg/Float64"; }
template <> const char* TypeName<Float32>() { return "std_msgs/msg/Float32"; }

namespace {

struct MsgText {
  const char* text;
  std::vector<const char*> depends;  ///< in the order rosbag2 appends them
};

const std::map<std::string, MsgText>& Texts() {
  static const std::map<std::string, MsgText> t = {
      {"builtin_interfaces/msg/Time", {"int32 sec\nuint32 nanosec\n", {}}},
      {"std_msgs/msg/Header", {"builtin_interfaces/Time stamp\nstring frame_id\n", {"builtin_interfaces/msg/Time"}}},
      {"geometry_msgs/msg/Vector3", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/msg/Point", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/msg/Quaternion", {"float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n", {}}},
      {"geometry_msgs/msg/Pose", {"Point position\nQuaternion orientation\n",
                                  {"geometry_msgs/msg/Point", "geometry_msgs/msg/Quaternion"}}},
      {"geometry_msgs/msg/PoseWithCovariance", {"Pose pose\nfloat64[36] covariance\n", {"geometry_msgs/msg/Pose"}}},
      {"geometry_msgs/msg/Twist", {"Vector3 linear\nVector3 angular\n", {"geometry_msgs/msg/Vector3"}}},
      {"geometry_msgs/msg/TwistWithCovariance", {"Twist twist\nfloat64[36] covariance\n", {"geometry_msgs/msg/Twist"}}},
      {"sensor_msgs/msg/Imu",
       {"std_msgs/Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n"
        "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n"
        "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n",
        {"std_msgs/msg/Header", "geometry_msgs/msg/Quaternion", "geometry_msgs/msg/Vector3"}}},
      {"nav_msgs/msg/Odometry",
       {"std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
        "geometry_msgs/TwistWithCovariance twist\n",
        {"std_msgs/msg/Header", "geometry_msgs/msg/PoseWithCovariance", "geometry_msgs/msg/TwistWithCovariance"}}},
      {"geometry_msgs/msg/PoseStamped",
       {"std_msgs/Header header\nPose pose\n", {"std_msgs/msg/Header", "geometry_msgs/msg/Pose"}}},
      {"geometry_msgs/msg/PoseWithCovarianceStamped",
       {"std_msgs/Header header\nPoseWithCovariance pose\n",
        {"std_msgs/msg/Header", "geometry_msgs/msg/PoseWithCovariance"}}},
      {"geometry_msgs/msg/PointStamped",
       {"std_msgs/Header header\nPoint point\n", {"std_msgs/msg/Header", "geometry_msgs/msg/Point"}}},
      {"geometry_msgs/msg/TwistStamped",
       {"std_msgs/Header header\nTwist twist\n", {"std_msgs/msg/Header", "geometry_msgs/msg/Twist"}}},
      {"sensor_msgs/msg/NavSatStatus",
       {"int8 STATUS_NO_FIX = -1\nint8 STATUS_FIX = 0\nint8 STATUS_SBAS_FIX = 1\nint8 STATUS_GBAS_FIX = 2\n"
        "int8 status\nuint16 SERVICE_GPS = 1\nuint16 SERVICE_GLONASS = 2\nuint16 SERVICE_COMPASS = 4\n"
        "uint16 SERVICE_GALILEO = 8\nuint16 service\n",
        {}}},
      {"sensor_msgs/msg/NavSatFix",
       {"std_msgs/Header header\nNavSatStatus status\nfloat64 latitude\nfloat64 longitude\nfloat64 altitude\n"
        "float64[9] position_covariance\nuint8 COVARIANCE_TYPE_UNKNOWN = 0\nuint8 COVARIANCE_TYPE_APPROXIMATED = 1\n"
        "uint8 COVARIANCE_TYPE_DIAGONAL_KNOWN = 2\nuint8 COVARIANCE_TYPE_KNOWN = 3\nuint8 position_covariance_type\n",
        {"std_msgs/msg/Header", "sensor_msgs/msg/NavSatStatus"}}},
      {"sensor_msgs/msg/Range",
       {"std_msgs/Header header\nuint8 ULTRASOUND=0\nuint8 INFRARED=1\nuint8 radiation_type\nfloat32 field_of_view\n"
        "float32 min_range\nfloat32 max_range\nfloat32 range\n",
        {"std_msgs/msg/Header"}}},
      {"sensor_msgs/msg/FluidPressure",
       {"std_msgs/Header header\nfloat64 fluid_pressure\nfloat64 variance\n", {"std_msgs/msg/Header"}}},
      {"std_msgs/msg/Bool", {"bool data\n", {}}},
      {"std_msgs/msg/String", {"string data\n", {}}},
      {"std_msgs/msg/Float64", {"float64 data\n", {}}},
      {"std_msgs/msg/Float32", {"float32 data\n", {}}},
  };
  return t;
}

void Dependencies(const std::string& type, std::vector<std::string>* out) {
  for (const char* d : Texts().at(type).depends) {
    bool seen = false;
    for (const auto& o : *out) seen = seen || o == d;
    if (!seen) {
      out->push_back(d);
      Dependencies(d, out);
    }
  }
}

}  // namespace

std::string Definition(const std::string& ros2_type) {
  auto it = Texts().find(ros2_type);
  if (it == Texts().end()) return "";
  std::string s = it->second.text;
  std::vector<std::string> deps;
  Dependencies(ros2_type, &deps);
  for (const auto& d : deps) s += std::string(80, '=') + "\nMSG: " + d + "\n" + Texts().at(d).text;
  return s;
}

}  // namespace msg

const std::vector<Conversion>& Conversions() { return ros_common::ConversionTable<Ros2Messages>(); }

}  // namespace kestrel::rosbag2
