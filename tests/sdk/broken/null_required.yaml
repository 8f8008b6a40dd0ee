kestrel: 1
name: broken
data: {source: csv, topics: {/imu: {file: imu.csv, type: imu}}}
bodies:
  uav: {motion: {plugin: imu_preintegration, topic: /imu}, states: {rate_hz: 10}}
factors:
  lidar: {plugin: position_prior, body: uav, topic: /p, sigma: [0.1, 0.1, 0.1], lever_arm: wrong}
