# The bundled example: IMU preintegration + 10 Hz position priors on a
# simulated 60 s figure-of-eight flight (data written by kestrel-figure8-sim).
kestrel: 1
name: figure8
description: IMU (200 Hz) + position priors (10 Hz, 0.1 m) on a simulated figure-of-eight

data:
  source: csv
  dir: data                      # relative to this file
  topics:
    /uav/imu:      {file: imu.csv,      type: imu}
    /uav/position: {file: position.csv, type: position}
    /uav/truth:    {file: truth.csv,    type: pose}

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

factors:
  position:
    plugin: position_prior
    body: uav
    topic: /uav/position
    sigma: 0.1

estimator:
  type: batch
  solver: {max_iterations: 100}
  covariance: true

outputs:
  dir: results/${name}
  trajectory: [tum, csv]
