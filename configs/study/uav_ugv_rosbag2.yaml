# configs/study/uav_ugv.yaml on the simulator's ROS 2 bag (MCAP) instead of its CSV files:
#   kestrel simulate configs/scenarios/uav_ugv.yaml -o examples/uav_ugv/data --set output.rosbag2=true
#   kestrel run configs/study/uav_ugv_rosbag2.yaml
# The same topics as the ROS1 bag pipeline (uav_ugv_bag.yaml), read by the rosbag2 source;
# the trajectories equal the ROS1 bag run's exactly (tests/plugins/rosbag2_source_test.cpp).
extends: uav_ugv_bag.yaml
data:
  source: rosbag2
  file: ../../examples/uav_ugv/data/uav_ugv_ros2
