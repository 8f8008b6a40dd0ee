# The study's eight measurement-update combinations (docs/study.md, Table II/III)
# on the simulated UAV+UGV scenario, over several seeds (each seed simulates a
# fresh realisation of configs/scenarios/uav_ugv.yaml).
# Run: kestrel experiment configs/paper/experiment.yaml
kestrel_experiment: 1
name: paper
description: IMU + LiDAR, + UWB, + altimeter, + hover (0.01, 0.05, 0.1 m/s), + velocity, + hover + velocity
pipeline: pipeline.yaml                 # IMU + LiDAR + UWB on the simulated bag
scenario:                               # one fresh realisation per seed
  file: ../scenarios/uav_ugv.yaml
  set: {output.csv: true}               # the bag for the runs, CSV truth for the figures
data_key: data.file                     # each run reads <data>/seed_N/uav_ugv.bag
data_file: uav_ugv.bag
seeds: {count: 3, first: 1}
metrics: {body: uav, frame: ned}
# Paired tables (tables/paired_{rms,max}): each variant against the one the
# study's findings compare it with, seed by seed (docs/paper-reproduction.md).
compare: {baseline: [imu_lidar, imu_lidar_uwb, uwb_alt, uwb_alt_hover_0.01, uwb_alt_hover_0.05, uwb_alt_vel]}
# With --backend slurm: runs of ~10 s, four to a task (docs/experiments.md, docs/performance.md 8).
slurm: {time: "00:20:00", mem: 1G, runs_per_task: 4}
figures: true
variants:
  imu_lidar:
    description: IMU + LiDAR
    set: {factors.uwb.enabled: false, factors.badger.enabled: false}
  imu_lidar_uwb:
    description: IMU + LiDAR + UWB
  uwb_alt:
    description: IMU + LiDAR + UWB + altimeter
    set: {factors.altimeter.enabled: true}
  uwb_alt_hover_0.01:
    description: "... + hover (0.01 m/s)"
    set: {factors.altimeter.enabled: true, factors.hover.enabled: true, factors.hover.sigma: 0.01}
  uwb_alt_hover_0.05:
    description: "... + hover (0.05 m/s)"
    set: {factors.altimeter.enabled: true, factors.hover.enabled: true, factors.hover.sigma: 0.05}
  uwb_alt_hover_0.1:
    description: "... + hover (0.1 m/s)"
    set: {factors.altimeter.enabled: true, factors.hover.enabled: true, factors.hover.sigma: 0.1}
  uwb_alt_vel:
    description: IMU + LiDAR + UWB + altimeter + velocity
    set: {factors.altimeter.enabled: true, factors.velocity.enabled: true}
  uwb_alt_vel_hover:
    description: "... + hover (0.01 m/s) + velocity"
    set: {factors.altimeter.enabled: true, factors.velocity.enabled: true, factors.hover.enabled: true, factors.hover.sigma: 0.01}
