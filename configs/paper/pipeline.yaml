# The study's base pipeline for configs/paper/experiment.yaml: IMU + LiDAR + UWB
# (UGV position variables with odometry priors) on the simulator's ROS bag, with
# the study's noise table (docs/study.md, Table I) where it applies. Altimeter,
# hover and velocity are declared but off; the experiment's variants switch them on.
extends: ../study/uav_ugv_bag.yaml
name: paper
description: the study's base pipeline (IMU + LiDAR + UWB) on the simulated ROS bag

factors:
  # The autopilot's report is late (0.3 s) and sometimes wrong (0.5 % of reports):
  # a state is constrained only once the report has said "hover" for 0.5 s, so a
  # single false report (0.1 s) never constrains a moving UAV.
  hover: {settle: 0.5}
