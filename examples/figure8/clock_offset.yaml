# The figure-of-eight with the position sensor's clock offset as an unknown
# (docs/pipeline.md 5.2): estimated with the trajectory, reported in summary.json
# (variables) and variables.csv. With the fixes stamped 80 ms late (below) it comes out
# near -0.08 s (measured -0.076 +- 0.005 s, seed 1).
#   build/bin/kestrel run examples/figure8/clock_offset.yaml \
#       --set data.topics./uav/position.time_offset_s=0.08    # fixes stamped 80 ms late
kestrel: 1
extends: pipeline.yaml
name: figure8_clock_offset
variables:
  fix_clock: {type: vector, dim: 1, prior: {sigma: 0.5}}   # s, the fixes' clock behind the IMU's
factors:
  position: {time_offset: fix_clock}
