#include "kestrel/measurement.hpp"

namespace kestrel {

const std::vector<MeasurementType>& MeasurementTypes() {
  static const std::vector<MeasurementType> types = {
      {"imu", {"ax", "ay", "az", "wx", "wy", "wz"},
       "specific force (m/s^2) and angular rate (rad/s) in the IMU (body) frame"},
      {"position", {"x", "y", "z"}, "position (m) in the world frame"},
      {"pose", {"x", "y", "z", "qx", "qy", "qz", "qw"},
       "position (m) and attitude quaternion R_WB (Hamilton, x y z w) in the world frame"},
      {"orientation", {"qx", "qy", "qz", "qw"},
       "attitude quaternion R_WS of the sensor frame in the world frame (Hamilton, x y z w); covariance 3x3 "
       "about the sensor's axes"},
      {"geodetic", {"lat", "lon", "alt"},
       "latitude and longitude (deg), altitude above the WGS-84 ellipsoid (m); covariance 3x3 east, north, up (m^2); "
       "the fix status in Measurement::label (no_fix, fix, sbas_fix, gbas_fix) when the source has it"},
      {"velocity", {"vx", "vy", "vz"}, "velocity (m/s); frame set by the consuming plugin"},
      {"range", {"range"}, "distance (m)"},
      {"scalar", {"value"}, "one number; unit set by the consuming plugin"},
      {"flag", {"value"}, "boolean as 0 or 1"},
      {"mode", {}, "a text label, e.g. an autopilot mode; in Measurement::label", "mode"},
  };
  return types;
}

const MeasurementType* FindMeasurementType(const std::string& name) {
  for (const auto& t : MeasurementTypes())
    if (t.name == name) return &t;
  return nullptr;
}

}  // namespace kestrel
