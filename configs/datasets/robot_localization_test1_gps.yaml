# robot_localization_test1.yaml plus the bag's GPS fixes (/fix, sensor_msgs/NavSatFix, ~2.5 Hz,
# SBAS status, covariance diag(0.81, 0.81, 3.24) m^2), converted to ENU about the first fix.
# What they do: docs/datasets.md. The antenna's mounting is not in the peer's launch file: it is
# taken at base_link's origin (a lever arm of a metre or less, well inside the fixes' noise).
#   kestrel run configs/datasets/robot_localization_test1_gps.yaml
extends: robot_localization_test1.yaml
name: robot_localization_test1_gps
description: Husky, IMU + wheel odometry + GPS fixes (GeographicLib local ENU)
data:
  topics:
    /fix: {type: geodetic}
bodies:
  husky:
    prior: {position: 5}     # the world origin is the first fix, not the first state
factors:
  gps:
    plugin: gnss_position
    body: husky
    topic: /fix
    frame: enu
    sigma_from: message
