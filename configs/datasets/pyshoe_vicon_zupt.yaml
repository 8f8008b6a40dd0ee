# A foot-mounted IMU walking in a Vicon room (../shared/data/pyshoe-vicon-zupt, PyShoe's VICON
# set), read as it is from its .mat file: 200 Hz IMU, the Vicon foot positions as truth (position
# only, compared after an SE(3) alignment: the IMU's frame in the room is not given), and
# zero-velocity updates from Kestrel's SHOE detector (a stream) through the hover factor.
#   kestrel run configs/datasets/pyshoe_vicon_zupt.yaml
#   ... --set factors.zupt.topic=/zv_vicon    # the Vicon stance labels instead
#   ... --set streams.shoe.reference=/zv_shoe # the detector against PyShoe's own output
# Results: docs/datasets.md.
kestrel: 1
name: pyshoe_vicon_zupt
description: foot-mounted IMU + zero-velocity updates (Vicon labels or Kestrel's SHOE detector), Vicon truth
data:
  source: mat
  file: ../../../shared/data/pyshoe-vicon-zupt/data/vicon/processed/2017-11-22-11-22-03.mat   # --set data.file=...
  time: ts
  topics:
    /imu:   {variable: imu, type: imu}
    /vicon: {variable: gt, type: position}
    /zv_vicon: {variable: zv_vicon_opt, type: flag}
    /zv_shoe: {variable: zv_shoe_opt, type: flag}   # PyShoe's own SHOE output, stored in the file
streams:
  # SHOE (Skog et al. 2010) as PyShoe runs it on its VICON set (process_error_vicon.py): blocks of
  # 5 samples, sigma_a 0.00098 m/s^2, sigma_w 8.7266463e-5 rad/s, g 9.8029, and this trial's
  # threshold G_shoe_opt (2.75e6). It reproduces zv_shoe_opt exactly (docs/datasets.md); its
  # precision and recall against the Vicon stance labels are in summary.json (streams.shoe.reference).
  shoe: {plugin: stationary_detector, input: /imu, window: 5, windowing: blocks, sigma_accel: 0.00098,
         sigma_gyro: 8.7266463e-5, gravity: 9.8029, threshold: 2.75e+6, reference: /zv_vicon}
frame: ned   # the accelerometer reads -9.8 on z at rest: z points down
bodies:
  foot:
    motion:
      plugin: imu_preintegration
      topic: /imu
      gravity: [0, 0, 9.81]
      noise: {accel: 0.05, gyro: 0.005, accel_bias_rw: 1.0e-3, gyro_bias_rw: 1.0e-4}
    states: {rate_hz: 100}
    truth: /vicon
    truth_alignment: se3
    initial: {from: sensors, still_s: 0.5}
    # A calibrated MEMS IMU (a MicroStrain, says PyShoe's script): biases within 0.01 m/s^2, 0.001 rad/s.
    prior: {attitude_deg: [2, 2, 0.01], position: 0.001, velocity: 0.01, accel_bias: 0.01, gyro_bias: 0.001}
factors:
  zupt: {plugin: hover, body: foot, topic: shoe, sigma: 0.01}   # PyShoe's ZUPT sigma
estimator: {type: batch}
outputs: {trajectory: [tum, csv]}
