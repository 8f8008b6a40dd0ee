# robot_localization's test1.bag (../shared/data/robot-localization-test1-bag), read as it is:
# a Clearpath Husky with a Microstrain 3DM-GX2 IMU mounted rotated on base_link, and wheel
# odometry. The same information as the peer's own test (robot_localization,
# test/test_ekf_localization_node_bag1.test): the IMU's orientation, angular rate and
# acceleration, the odometry's body-frame velocity, and its static transform
# base_link -> imu_link (static_transform_publisher 0 -0.3 0.52 -1.5708 0 1.5708: x y z yaw pitch roll).
#   kestrel run configs/datasets/robot_localization_test1.yaml
# Results: docs/datasets.md. Peer's target for the final position: (-40.0454, -76.9988, -2.6974) +- 1.0452 m.
kestrel: 1
name: robot_localization_test1
description: Husky, IMU (with its orientation) + wheel-odometry velocity, frames from the peer's launch file
data:
  source: rosbag
  file: ../../../shared/data/robot-localization-test1-bag/test/test1.bag   # --set data.file=... elsewhere
  topics:
    /imu/data: {type: imu}
    /imu/orientation: {ros_topic: /imu/data, type: orientation}
    /husky_velocity_controller/odom: {type: velocity}
frame: enu
frames:
  imu_link:
    parent: base_link
    rotation_rpy_deg: [90, 0, -90]
    translation: [0, -0.3, 0.52]
bodies:
  husky:
    frame: base_link
    motion:
      plugin: imu_preintegration
      topic: /imu/data
      sensor_frame: imu_link
      gravity: [0, 0, -9.81]
      noise: {accel: 0.05, gyro: 0.005, accel_bias_rw: 1.0e-3, gyro_bias_rw: 1.0e-4}
    states: {rate_hz: 10}
    prior: {attitude_deg: 180, position: 0.01, velocity: 0.1, accel_bias: 0.5, gyro_bias: 0.05}
factors:
  imu_attitude:
    plugin: orientation_prior
    body: husky
    topic: /imu/orientation
    sensor_frame: imu_link
    sigma_from: message
  wheel_odometry:
    plugin: velocity
    body: husky
    topic: /husky_velocity_controller/odom
    frame: body
    sigma_from: message
outputs: {trajectory: [tum, csv]}
