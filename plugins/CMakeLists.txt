# Bundled plugins. Each folder builds one plugin with kestrel_add_plugin();
# the engine links none of them.
add_subdirectory(altimeter)
add_subdirectory(csv_source)
add_subdirectory(hover)
add_subdirectory(imu_preintegration)
add_subdirectory(position_prior)
add_subdirectory(uwb_range)
add_subdirectory(velocity)
