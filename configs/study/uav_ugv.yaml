# The study's set-up on simulated data (kestrel simulate configs/scenarios/uav_ugv.yaml
# --csv; docs/simulator.md): a UAV flying
# about 2 m above a UGV, with IMU, gappy LiDAR detections of the UAV by the
# UGV, UWB ranges UAV-UGV, the UGV's own odometry, an altimeter, visual-odometry
# velocity and the autopilot's hover flag. Altimeter, hover and velocity are
# off here; variants switch them on (see configs/study/*.yaml, or --set).
kestrel: 1
name: uav_ugv
description: IMU + LiDAR + UWB (UGV position variables with odometry priors)

data:
  source: csv
  dir: ../../examples/uav_ugv/data      # kestrel simulate configs/scenarios/uav_ugv.yaml --csv -o examples/uav_ugv/data
  topics:
    /uav/imu:             {file: uav_imu.csv,     type: imu}
    /uav/truth:           {file: uav_truth.csv,   type: pose}
    /ugv/truth:           {file: ugv_truth.csv,   type: pose}
    /ugv/odom:            {file: ugv_odom.csv,    type: position}
    /ugv/lidar/uav:       {file: lidar.csv,       type: position}
    /uwb/range:           {file: uwb.csv,         type: range}
    /uav/altimeter:       {file: altimeter.csv,   type: range}
    /uav/vo/velocity:     {file: vo_velocity.csv, type: velocity}
    /uav/autopilot/hover: {file: hover.csv,       type: flag}

frame: enu

bodies:
  uav:
    motion:
      plugin: imu_preintegration
      topic: /uav/imu
      gravity: [0, 0, -9.81]
      noise: {accel: 0.02, gyro: 0.002, accel_bias_rw: 1.0e-4, gyro_bias_rw: 1.0e-5}
    states: {rate_hz: 10}
    truth: /uav/truth
    initial: {from: truth}
    prior: {accel_bias: 0.5, gyro_bias: 0.05}
  ugv:                                   # the study's "Badger": position variables only
    kind: position
    states: {follow: uav}
    truth: /ugv/truth

factors:
  lidar:     {plugin: position_prior, body: uav, topic: /ugv/lidar/uav, sigma: 0.1}
  badger:    {plugin: position_prior, body: ugv, topic: /ugv/odom, sigma: 0.1}
  uwb:       {plugin: uwb_range, between: [uav, ugv], topic: /uwb/range, sigma: 0.1}
  altimeter: {plugin: altimeter, body: uav, topic: /uav/altimeter, sigma: 0.1, enabled: false}
  hover:     {plugin: hover, body: uav, topic: /uav/autopilot/hover, sigma: 0.05, enabled: false}
  velocity:  {plugin: velocity, body: uav, topic: /uav/vo/velocity, frame: body, sigma: 0.02, enabled: false}

estimator:
  type: batch
  solver: {max_iterations: 100}

outputs:
  dir: results/${name}
  trajectory: [tum, csv]
