# The figure-of-eight example read from a JSON-lines log by the out-of-tree
# `jsonl` data source (put its folder on KESTREL_PLUGIN_PATH).
kestrel: 1
name: jsonl_figure8
data:
  source: jsonl
  file: sample.jsonl
bodies:
  uav:
    motion:
      plugin: imu_preintegration
      topic: /uav/imu
      noise: {accel: 0.02, gyro: 0.002, accel_bias_rw: 1.0e-4, gyro_bias_rw: 1.0e-5}
    states: {rate_hz: 10}
    truth: /uav/truth
    initial: {from: truth}
factors:
  position: {plugin: position_prior, body: uav, topic: /uav/position, sigma: 0.1}
outputs:
  dir: results/${name}
  trajectory: [tum, csv]
