// ROS 2 Humble .msg definitions of the types the interop bags carry, and the "complete message
// definition" text that rosbag2 stores with each topic (MCAP schema, encoding "ros2msg").
//
// The texts follow the .msg files a Humble install ships (common_interfaces 4.2.x, rcl_interfaces
// 1.2.x): fields, constants and default values are Humble's, and the comments are kept, because
// rosbag2 copies the installed file verbatim and a reader has to cope with all of it (a reader must
// not depend on the comment wording). Each file ends in "\n".
//
// completeDefinition() concatenates them the way rosbag2_cpp's LocalMessageDefinitionSource does:
// the root text, then for every dependency not yet written, depth first, in sorted order of the
// names as the .msg text spells them (a bare "Point" inside geometry_msgs is "geometry_msgs/Point"):
//   "\n" + 80 '=' + "\n" + "MSG: <name>\n" + <text of that dependency>
// rosbag2 writes <name> as referenced ("MSG: std_msgs/Header"); the rosbag2 design document shows
// the resource name form ("MSG: std_msgs/msg/Header"). Both occur in the wild; `nameStyle` picks one.

const PRIMITIVES = new Set([
  "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
  "int32", "uint32", "int64", "uint64", "string", "wstring",
]);

export const MSG_TEXTS = {
  "builtin_interfaces/msg/Time": `# This message communicates ROS Time defined here:
# https://design.ros2.org/articles/clock_and_time.html

# The seconds component, valid over all int32 values.
int32 sec

# The nanoseconds component, valid in the range [0, 10e9).
uint32 nanosec
`,
  "std_msgs/msg/Header": `# Standard metadata for higher-level stamped data types.
# This is generally used to communicate timestamped data
# in a particular coordinate frame.

# Two-integer timestamp that is expressed as seconds and nanoseconds.
builtin_interfaces/Time stamp

# Transform frame with which this data is associated.
string frame_id
`,
  "std_msgs/msg/Bool": `# This was originally provided as an example message.
# It is deprecated as of Foxy, it is recommended to create your own
# semantically meaningful message.
# However if you would like to continue using this please use the equivalent in example_msgs.

bool data
`,
  "std_msgs/msg/String": `# This was originally provided as an example message.
# It is deprecated as of Foxy, it is recommended to create your own
# semantically meaningful message.
# However if you would like to continue using this please use the equivalent in example_msgs.

string data
`,
  "std_msgs/msg/Float64": `# This was originally provided as an example message.
# It is deprecated as of Foxy, it is recommended to create your own
# semantically meaningful message.
# However if you would like to continue using this please use the equivalent in example_msgs.

float64 data
`,
  "std_msgs/msg/Float32": `# This was originally provided as an example message.
# It is deprecated as of Foxy, it is recommended to create your own
# semantically meaningful message.
# However if you would like to continue using this please use the equivalent in example_msgs.

float32 data
`,
  "geometry_msgs/msg/Point": `# This contains the position of a point in free space
float64 x
float64 y
float64 z
`,
  "geometry_msgs/msg/Quaternion": `# This represents an orientation in free space in quaternion form.

float64 x 0
float64 y 0
float64 z 0
float64 w 1
`,
  "geometry_msgs/msg/Vector3": `# This represents a vector in free space.

# This is semantically different than a point.
# A vector is always anchored at the origin.
# When a transform is applied to a vector, only the rotational component is applied.

float64 x
float64 y
float64 z
`,
  "geometry_msgs/msg/Pose": `# A representation of pose in free space, composed of position and orientation.

Point position
Quaternion orientation
`,
  "geometry_msgs/msg/PoseStamped": `# A Pose with reference coordinate frame and timestamp

std_msgs/Header header
Pose pose
`,
  "geometry_msgs/msg/PoseWithCovariance": `# This represents a pose in free space with uncertainty.

Pose pose

# Row-major representation of the 6x6 covariance matrix
# The orientation parameters use a fixed-axis representation.
# In order, the parameters are:
# (x, y, z, rotation about X axis, rotation about Y axis, rotation about Z axis)
float64[36] covariance
`,
  "geometry_msgs/msg/PoseWithCovarianceStamped": `# This expresses an estimated pose with a reference coordinate frame and timestamp

std_msgs/Header header
PoseWithCovariance pose
`,
  "geometry_msgs/msg/PointStamped": `# This represents a Point with reference coordinate frame and timestamp

std_msgs/Header header
Point point
`,
  "geometry_msgs/msg/Twist": `# This expresses velocity in free space broken into its linear and angular parts.

Vector3  linear
Vector3  angular
`,
  "geometry_msgs/msg/TwistStamped": `# A twist with reference coordinate frame and timestamp

std_msgs/Header header
Twist twist
`,
  "geometry_msgs/msg/TwistWithCovariance": `# This expresses velocity in free space with uncertainty.

Twist twist

# Row-major representation of the 6x6 covariance matrix
# The orientation parameters use a fixed-axis representation.
# In order, the parameters are:
# (x, y, z, rotation about X axis, rotation about Y axis, rotation about Z axis)
float64[36] covariance
`,
  "nav_msgs/msg/Odometry": `# This represents an estimate of a position and velocity in free space.
# The pose in this message should be specified in the coordinate frame given by header.frame_id
# The twist in this message should be specified in the coordinate frame given by the child_frame_id

# Includes the frame id of the pose parent.
std_msgs/Header header

# Frame id the pose points to. The twist is in this coordinate frame.
string child_frame_id

# Estimated pose that is typically relative to a fixed world frame.
geometry_msgs/PoseWithCovariance pose

# Estimated linear and angular velocity relative to child_frame_id.
geometry_msgs/TwistWithCovariance twist
`,
  "sensor_msgs/msg/Imu": `# This is a message to hold data from an IMU (Inertial Measurement Unit)
#
# Accelerations should be in m/s^2 (not in g's), and rotational velocity should be in rad/sec
#
# If the covariance of the measurement is known, it should be filled in (if all you know is the
# variance of each measurement, e.g. from the datasheet, just put those along the diagonal)
# A covariance matrix of all zeros will be interpreted as "covariance unknown", and to use the
# data a covariance will have to be assumed or gotten from some other source
#
# If you have no estimate for one of the data elements (e.g. your IMU doesn't produce an
# orientation estimate), please set element 0 of the associated covariance matrix to -1
# If you are interpreting this message, please check for a value of -1 in the first element of each
# covariance matrix, and disregard the associated estimate.

std_msgs/Header header

geometry_msgs/Quaternion orientation
float64[9] orientation_covariance # Row major about x, y, z axes

geometry_msgs/Vector3 angular_velocity
float64[9] angular_velocity_covariance # Row major about x, y, z axes

geometry_msgs/Vector3 linear_acceleration
float64[9] linear_acceleration_covariance # Row major x, y z
`,
  "sensor_msgs/msg/NavSatStatus": `# Navigation Satellite fix status for any Global Navigation Satellite System.
#
# Whether to output an augmented fix is determined by both the fix
# type and the last time differential corrections were received.  A
# fix is valid when status >= STATUS_FIX.

int8 STATUS_NO_FIX =  -1        # unable to fix position
int8 STATUS_FIX =      0        # unaugmented fix
int8 STATUS_SBAS_FIX = 1        # with satellite-based augmentation
int8 STATUS_GBAS_FIX = 2        # with ground-based augmentation

int8 status

# Bits defining which Global Navigation Satellite System signals were
# used by the receiver.

uint16 SERVICE_GPS =     1
uint16 SERVICE_GLONASS = 2
uint16 SERVICE_COMPASS = 4      # includes BeiDou.
uint16 SERVICE_GALILEO = 8

uint16 service
`,
  "sensor_msgs/msg/NavSatFix": `# Navigation Satellite fix for any Global Navigation Satellite System
#
# Specified using the WGS 84 reference ellipsoid

# header.stamp specifies the ROS time for this measurement (the
#        corresponding satellite time may be reported using the
#        sensor_msgs/TimeReference message).
#
# header.frame_id is the frame of reference reported by the satellite
#        receiver, usually the location of the antenna.  This is a
#        Euclidean frame relative to the vehicle, not a reference
#        ellipsoid.
std_msgs/Header header

# Satellite fix status information.
NavSatStatus status

# Latitude [degrees]. Positive is north of equator; negative is south.
float64 latitude

# Longitude [degrees]. Positive is east of prime meridian; negative is west.
float64 longitude

# Altitude [m]. Positive is above the WGS 84 ellipsoid
# (quiet NaN if no altitude is available).
float64 altitude

# Position covariance [m^2] defined relative to a tangential plane
# through the reported position. The components are East, North, and
# Up (ENU), in row-major order.
#
# Beware: this coordinate system exhibits singularities at the poles.
float64[9] position_covariance

# If the covariance of the fix is known, fill it in completely. If the
# GPS receiver provides the variance of each measurement, put them
# along the diagonal. If only Dilution of Precision is available,
# estimate an approximate covariance from that.

uint8 COVARIANCE_TYPE_UNKNOWN = 0
uint8 COVARIANCE_TYPE_APPROXIMATED = 1
uint8 COVARIANCE_TYPE_DIAGONAL_KNOWN = 2
uint8 COVARIANCE_TYPE_KNOWN = 3

uint8 position_covariance_type
`,
  "sensor_msgs/msg/Range": `# Single range reading from an active ranger that emits energy and reports
# one range reading that is valid along an arc at the distance measured.
# This message is  not appropriate for laser scanners. See the LaserScan
# message if you are working with a laser scanner.

# This message also can represent a fixed-distance (binary) ranger.  This
# sensor will have min_range===max_range===distance of detection.
# These sensors follow REP 117 and will output -Inf if the object is detected
# and +Inf if the object is outside of the detection range.

std_msgs/Header header # timestamp in the header is the time the ranger
                             # returned the distance reading

# Radiation type enums
# If you want a value added to this list, send an email to the ros-users list
uint8 ULTRASOUND=0
uint8 INFRARED=1

uint8 radiation_type    # the type of radiation used by the sensor
                        # (sound, IR, etc) [enum]

float32 field_of_view   # the size of the arc that the distance reading is
                        # valid for [rad]
                        # the object causing the range reading may have
                        # been anywhere within -field_of_view/2 and
                        # field_of_view/2 at the measured range.
                        # 0 angle corresponds to the x-axis of the sensor.

float32 min_range       # minimum range value [m]
float32 max_range       # maximum range value [m]
                        # Fixed distance rangers require min_range==max_range

float32 range           # range data [m]
                        # (Note: values < range_min or > range_max should be discarded)
                        # Fixed distance rangers only output -Inf or +Inf.
                        # -Inf represents a detection within fixed distance.
                        # (Detection too close to the sensor to quantify)
                        # +Inf represents no detection within the fixed distance.
                        # (Object out of range)
`,
  "sensor_msgs/msg/FluidPressure": `# Single pressure reading.  This message is appropriate for measuring the
# pressure inside of a fluid (air, water, etc).  This also includes
# atmospheric or barometric pressure.

# This message is not appropriate for force/pressure contact sensors.

std_msgs/Header header # timestamp of the measurement
                             # frame_id is the location of the pressure sensor

float64 fluid_pressure       # Absolute pressure reading in Pascals.

float64 variance             # 0 is interpreted as variance unknown
`,
};

const SEPARATOR = "=".repeat(80);

// "std_msgs/Header" or "std_msgs/msg/Header" -> "std_msgs/msg/Header"
function resourceName(name) {
  const parts = name.split("/");
  return parts.length === 2 ? `${parts[0]}/msg/${parts[1]}` : name;
}

// The complex types a .msg text uses, as it spells them (package added where it is left out),
// sorted: the set rosbag2 iterates over.
function dependencies(text, pkg) {
  const deps = new Set();
  for (const line of text.split("\n")) {
    const match = /^\s*([A-Za-z0-9_/]+)(?:\[[^\]]*\])?\s+/.exec(line);
    if (match && !PRIMITIVES.has(match[1])) {
      deps.add(match[1].includes("/") ? match[1] : `${pkg}/${match[1]}`);
    }
  }
  return [...deps].sort();
}

/**
 * The complete ros2msg definition of `type` ("sensor_msgs/msg/Imu"), as rosbag2 stores it.
 * nameStyle "rosbag2": "MSG: std_msgs/Header" (what rosbag2_cpp writes);
 * nameStyle "resource": "MSG: std_msgs/msg/Header" (the form of the rosbag2 design document).
 */
export function completeDefinition(type, nameStyle = "rosbag2") {
  if (nameStyle !== "rosbag2" && nameStyle !== "resource") {
    throw new Error(`unknown nameStyle ${nameStyle}`);
  }
  const written = new Set();
  const append = (name) => {
    const key = resourceName(name);
    const text = MSG_TEXTS[key];
    if (text === undefined) {
      throw new Error(`no .msg text for ${key}`);
    }
    let result = text;
    for (const dep of dependencies(text, key.split("/")[0])) {
      if (!written.has(dep)) {
        written.add(dep);
        const shown = nameStyle === "rosbag2" ? dep : resourceName(dep);
        result += `\n${SEPARATOR}\nMSG: ${shown}\n${append(dep)}`;
      }
    }
    return result;
  };
  return append(type);
}
