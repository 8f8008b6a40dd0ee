# Fixed-lag against batch on the study scenario with every factor on
# (docs/paper-reproduction.md, "Online estimation"): the smoothed fixed-lag
# trajectory at windows of 0.5, 1, 3 and 10 s beside the batch solution,
# paired over seeds. The real-time RMS of each fixed-lag run is in its
# summary.json (bodies.uav.realtime_metrics).
# Run: kestrel experiment configs/paper/estimators.yaml --seeds 10
kestrel_experiment: 1
name: estimators
description: batch and fixed-lag (0.5, 1, 3, 10 s) with every factor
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
  batch:
    description: batch (every factor)
    set: {factors.altimeter.enabled: true, factors.hover.enabled: true, factors.velocity.enabled: true}
  fixed_lag_0.5:
    description: fixed-lag 0.5 s
    set: {factors.altimeter.enabled: true, factors.hover.enabled: true, factors.velocity.enabled: true, estimator.type: fixed_lag, estimator.window_s: 0.5}
  fixed_lag_1:
    description: fixed-lag 1 s
    set: {factors.altimeter.enabled: true, factors.hover.enabled: true, factors.velocity.enabled: true, estimator.type: fixed_lag, estimator.window_s: 1}
  fixed_lag_3:
    description: fixed-lag 3 s
    set: {factors.altimeter.enabled: true, factors.hover.enabled: true, factors.velocity.enabled: true, estimator.type: fixed_lag, estimator.window_s: 3}
  fixed_lag_10:
    description: fixed-lag 10 s
    set: {factors.altimeter.enabled: true, factors.hover.enabled: true, factors.velocity.enabled: true, estimator.type: fixed_lag, estimator.window_s: 10}
  # The same with a 1 degree prior on the first state's attitude (the study's
  # UAV starts from a known attitude): without it, yaw is unobservable until
  # the UAV first accelerates, and a causal estimator cannot know it then.
  batch_att:
    description: batch, first-state attitude prior 1 deg
    set: {factors.altimeter.enabled: true, factors.hover.enabled: true, factors.velocity.enabled: true, bodies.uav.prior.attitude_deg: 1}
  fixed_lag_1_att:
    description: fixed-lag 1 s, first-state attitude prior 1 deg
    set: {factors.altimeter.enabled: true, factors.hover.enabled: true, factors.velocity.enabled: true, bodies.uav.prior.attitude_deg: 1, estimator.type: fixed_lag, estimator.window_s: 1}
  fixed_lag_3_att:
    description: fixed-lag 3 s, first-state attitude prior 1 deg
    set: {factors.altimeter.enabled: true, factors.hover.enabled: true, factors.velocity.enabled: true, bodies.uav.prior.attitude_deg: 1, estimator.type: fixed_lag, estimator.window_s: 3}
