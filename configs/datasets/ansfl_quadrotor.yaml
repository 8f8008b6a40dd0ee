# A DJI Phantom 4 RTK carrying Xsens DOT IMUs (../shared/data/ansfl-quadrotor-mimu-rtk), read as it
# is: the DOT's CSV (120 Hz, gyro in deg/s, its on-board Euler angles), the drone's RTK track
# (GT.csv, 10 Hz, North/East/Down from the path's start). The world is ENU (the DOT's attitude is
# referenced to ENU): the RTK's North/East/Down become East/North/Up through a stream.
#   kestrel run configs/datasets/ansfl_quadrotor.yaml                      # StraightLine path_1
#   --set data.dir=.../StraightLine/path_2 ... --set streams.rtk_gap.from_s=... to move the outage
# The RTK at 1 Hz with an 8 s outage are the position priors; the full-rate RTK is the truth.
# Results: docs/datasets.md.
kestrel: 1
name: ansfl_quadrotor
description: quadrotor, one Xsens DOT + 1 Hz RTK with an 8 s outage; truth = full-rate RTK
data:
  source: csv
  dir: ../../../shared/data/ansfl-quadrotor-mimu-rtk/StraightLine/path_1   # --set data.dir=...
  topics:
    /dot/imu:
      file: IMU_1.csv
      type: imu
      columns: [Acc_X, Acc_Y, Acc_Z, Gyr_X, Gyr_Y, Gyr_Z]
      units: [m/s^2, m/s^2, m/s^2, deg/s, deg/s, deg/s]
    /dot/attitude:
      file: IMU_1.csv
      type: orientation
      euler: zyx
      columns: [Euler_X, Euler_Y, Euler_Z]
      units: deg
    /rtk/ned: {file: GT.csv, type: position, columns: [East, North, Down]}
streams:
  rtk: {plugin: scale, input: /rtk/ned, factor: [1, 1, -1]}        # (E, N, D) -> (E, N, U)
  rtk_1hz: {plugin: decimate, input: rtk, rate_hz: 1}
  rtk_gap: {plugin: outage, input: rtk_1hz, from_s: 8, to_s: 16}    # an 8 s outage
frame: enu
bodies:
  drone:
    motion:
      plugin: imu_preintegration
      topic: /dot/imu
      gravity: [0, 0, -9.81]
      noise: {accel: 0.02, gyro: 0.002, accel_bias_rw: 1.0e-3, gyro_bias_rw: 1.0e-4}
    states: {rate_hz: 20}
    truth: rtk
    initial: {from: truth, attitude_from: /dot/attitude}
    prior: {attitude_deg: [2, 2, 20], position: 0.05, velocity: 0.2, accel_bias: 0.3, gyro_bias: 0.02}
factors:
  rtk: {plugin: position_prior, body: drone, topic: rtk_gap, sigma: 0.05}
outputs: {trajectory: [tum, csv]}
