kestrel_add_plugin(imu_preintegration SOURCES preintegration.cpp imu_factor.cpp imu_motion_model.cpp imu_mounting.cpp imu_plausibility.cpp plugin.cpp)
