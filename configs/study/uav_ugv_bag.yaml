# configs/study/uav_ugv.yaml on the simulator's ROS bag instead of its CSV files:
#   kestrel simulate configs/scenarios/uav_ugv.yaml -o examples/uav_ugv/data
#   kestrel run configs/study/uav_ugv_bag.yaml
# Same topics, same factors; the results equal the CSV run's (tests/sim).
extends: uav_ugv.yaml
data:
  source: rosbag
  dir: null
  file: ../../examples/uav_ugv/data/uav_ugv.bag
  topics:
    /uav/imu:             {type: imu, file: null}
    /uav/truth:           {type: pose, file: null}
    /ugv/truth:           {type: pose, file: null}
    /ugv/odom:            {type: position, file: null}
    /ugv/lidar/uav:       {type: position, file: null}
    /uwb/range:           {type: range, file: null}
    /uav/altimeter:       {type: range, file: null}
    /uav/vo/velocity:     {type: velocity, file: null}
    /uav/autopilot/hover: {type: flag, file: null}
# The bag's messages carry frame ids: the IMU's is uav/imu, mounted at the body origin, aligned.
frames:
  uav/imu: {parent: uav/base_link}
bodies:
  uav:
    frame: uav/base_link
    motion: {sensor_frame: uav/imu}
