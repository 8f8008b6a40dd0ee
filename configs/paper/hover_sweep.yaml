# A sensitivity study: the hover factor's sigma from 0.005 to 0.2 m/s (six
# values, evenly spaced in the logarithm) on IMU + LiDAR + UWB + altimeter,
# each seed compared with the same pipeline without hover.
# Run: kestrel experiment configs/paper/hover_sweep.yaml            (about 10 min on 2 cores)
#      kestrel experiment configs/paper/hover_sweep.yaml --backend slurm -o /shared/...   (docs/experiments.md)
kestrel_experiment: 1
name: hover_sweep
description: hover sigma 0.005 - 0.2 m/s against no hover, IMU + LiDAR + UWB + altimeter
pipeline: pipeline.yaml
scenario:
  file: ../scenarios/uav_ugv.yaml
  set: {output.csv: true}
data_key: data.file
data_file: uav_ugv.bag
seeds: {count: 10, first: 1}
metrics: {body: uav, frame: ned}
figures: true
compare: {baseline: uwb_alt}
slurm: {time: "00:10:00", mem: 1G, runs_per_task: 4}   # runs of ~10 s: four a task (docs/performance.md 8)
variants:
  uwb_alt:
    description: IMU + LiDAR + UWB + altimeter
    set: {factors.altimeter.enabled: true}
sweep:
  hover:
    description: "... + hover"
    base: uwb_alt
    set: {factors.hover.enabled: true}
    grid:
      factors.hover.sigma: {from: 0.005, to: 0.2, count: 6, log: true}
