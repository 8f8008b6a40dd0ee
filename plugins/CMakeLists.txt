# Bundled plugins. Each folder builds one plugin with kestrel_add_plugin();
# the engine links none of them.
add_subdirectory(altimeter)
add_subdirectory(csv_source)
add_subdirectory(gnss_position)
add_subdirectory(hover)
add_subdirectory(imu_preintegration)
add_subdirectory(mat_source)
add_subdirectory(orientation_prior)
add_subdirectory(position_prior)
add_subdirectory(ros_common)
add_subdirectory(streams)
# Optional: built only when librosbag_storage and the ROS message headers are found
# (rosbag_source/CMakeLists.txt prints why when they are not); sets KESTREL_HAVE_ROSBAG.
option(KESTREL_WITH_ROSBAG "Build the rosbag data source when librosbag_storage is installed" ON)
set(KESTREL_HAVE_ROSBAG OFF)
if(KESTREL_WITH_ROSBAG)
  add_subdirectory(rosbag_source)
else()
  message(STATUS "Kestrel: rosbag data source disabled (KESTREL_WITH_ROSBAG=OFF)")
endif()
set(KESTREL_HAVE_ROSBAG ${KESTREL_HAVE_ROSBAG} PARENT_SCOPE)
add_subdirectory(uwb_range)
add_subdirectory(velocity)
