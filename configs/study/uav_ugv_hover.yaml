# The study pipeline with the altimeter and the hover factor, and no gate on
# LiDAR: an extends overlay that sets plugin parameters without repeating
# `plugin:` and removes a key with null.
extends: uav_ugv.yaml
name: uav_ugv_hover
factors:
  altimeter: {enabled: true}
  hover: {enabled: true, sigma: 0.05, settle: 0.5}
  lidar: {gate: ~}
