# Does the altimeter make N/E worse? (docs/paper-reproduction.md, "Altimeter and
# initialisation"). IMU + LiDAR + UWB with and without the altimeter, each from
# the batch's default start (its fixed-lag pass) and started from the truth
# (initial.guess: truth): the paired differences and the final costs say
# whether the start-up scheme lands in the better minimum.
# Run: kestrel experiment configs/paper/altimeter_init.yaml --seeds 10
kestrel_experiment: 1
name: altimeter_init
description: IMU + LiDAR + UWB with and without the altimeter, from the fixed-lag start and from truth
pipeline: pipeline.yaml
scenario:
  file: ../scenarios/uav_ugv.yaml
  set: {output.csv: true}
data_key: data.file
data_file: uav_ugv.bag
seeds: {count: 10, first: 1}
metrics: {body: uav, frame: ned}
figures: false
variants:
  uwb:
    description: IMU + LiDAR + UWB
  uwb_alt:
    description: IMU + LiDAR + UWB + altimeter
    set: {factors.altimeter.enabled: true}
  uwb_truth:
    description: IMU + LiDAR + UWB, started from truth
    set: {bodies.uav.initial.guess: truth, bodies.ugv.initial.guess: truth}
  uwb_alt_truth:
    description: IMU + LiDAR + UWB + altimeter, started from truth
    set: {factors.altimeter.enabled: true, bodies.uav.initial.guess: truth, bodies.ugv.initial.guess: truth}
