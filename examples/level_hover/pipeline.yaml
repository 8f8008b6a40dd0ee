# The study's pipeline with hover, plus the out-of-tree level_hover factor
# (put its build folder on KESTREL_PLUGIN_PATH).
extends: ../../configs/study/uav_ugv.yaml
name: level_hover
factors:
  altimeter: {enabled: true}
  hover: {enabled: true}
  level: {plugin: level_hover, body: uav, topic: /uav/autopilot/hover, sigma_deg: 2.0, settle: 1.0}
