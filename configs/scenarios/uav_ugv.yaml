# The study's experiment (docs/study.md) as a simulated scenario: a motion-capture
# room, 150 s, a UGV driving a figure-of-eight at walking pace, a quadcopter taking
# off from it and following ~2 m above with four position-hold hovers.
# Every value here is the simulator's default, written out so that a study can be
# read (and changed) in one place; docs/simulator.md explains each sensor model.
#   kestrel simulate configs/scenarios/uav_ugv.yaml -o data/uav_ugv [--seed N] [--csv]
kestrel_scenario: 1
simulator: kestrel-uav-ugv-sim

seed: 1
duration: 150            # s
pattern_period: 150      # s: a longer run repeats the flight (hovers, LiDAR gaps) every 150 s
start_time: 100          # s, stamp of the first sample on the data's own clock
gravity: 9.81
truth_rate_hz: 100       # motion capture, both vehicles

ugv:
  path: {a: 6, b: 3, period: 60}     # 12 m x 6 m eight, 0.42-0.89 m/s
  start: 6                           # stands while the UAV takes off
  start_ramp: 3
  odometry:                          # FAST-LIO-like: smooth, slowly drifting
    rate_hz: 10
    sigma: 0.02
    drift_rw: 0.01                   # m/sqrt(s): ~0.12 m (1 sigma) after 150 s
    drift_rw_z: 0.002
    yaw_drift_rw: 0.0002             # rad/sqrt(s): ~0.14 deg after 150 s
    twist_sigma: 0.02

uav:
  altitude: 2
  follow_lag: 2                      # s behind the UGV on its path
  catch_up: 15                       # s to make up each hover's delay
  takeoff: {start: 1, duration: 4, ground_height: 0.3}
  hover:
    windows: [22, 29, 58, 64, 95, 103, 128, 135]
    ramp: 1.5
    jitter_scale: 1                  # position-hold jitter: hover speed RMS ~0.04 m/s

imu:                                 # MEMS flight-controller class (docs/simulator.md)
  rate_hz: 200
  accel_noise: 0.02                  # m/s^2/sqrt(Hz), vibration included
  gyro_noise: 0.002                  # rad/s/sqrt(Hz)
  accel_bias_rw: 1.0e-4
  gyro_bias_rw: 1.0e-5
  accel_bias: [0, 0, 0]
  gyro_bias: [0, 0, 0]
  accel_bias_sigma: 0.05             # per-seed turn-on bias, per axis
  gyro_bias_sigma: 0.003

lidar:                               # a 45-degree-FOV spinning LiDAR on the UGV
  rate_hz: 10
  sigma: 0.05
  mount: [0, 0, 0.5]
  visibility: field_of_view
  elevation_min: -22.5
  elevation_max: 22.5                # the UAV right above the UGV is not seen
  azimuth_fov: 360
  min_range: 1
  max_range: 12
  detection_probability: 0.8         # the conservative detection heuristic

uwb: {rate_hz: 20, sigma: 0.1, nlos_probability: 0.02, nlos_bias_mean: 0.5}
altimeter: {rate_hz: 20, sigma: 0.1}
vo: {rate_hz: 30, sigma: 0.02}
hover_flag: {rate_hz: 10, latency: 0.3, false_rate: 0.005}

output: {bag: true, csv: false, bag_name: uav_ugv.bag}
