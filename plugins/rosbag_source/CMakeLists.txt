# Data source "rosbag": ROS1 bags through Debian's librosbag_storage.
#
# The library's own CMake package pulls in ament (and fails with some python3
# installations), so headers and libraries are located directly. When they are
# missing the plugin is skipped: nothing else in the build depends on it.
# Debian packages: librosbag-storage-dev libroscpp-core-dev libstd-msgs-dev
# libgeometry-msgs-dev libsensor-msgs-dev libnav-msgs-dev (scripts/install-deps.sh).
find_path(KESTREL_ROSBAG_INCLUDE_DIR rosbag/bag.h)
find_path(KESTREL_ROSBAG_ROSTIME_INCLUDE_DIR ros/time.h)
find_path(KESTREL_ROSBAG_MSGS_INCLUDE_DIR NAMES sensor_msgs/Imu.h)
find_path(KESTREL_ROSBAG_NAV_MSGS_INCLUDE_DIR NAMES nav_msgs/Odometry.h)
find_path(KESTREL_ROSBAG_GEOMETRY_MSGS_INCLUDE_DIR NAMES geometry_msgs/PoseWithCovarianceStamped.h)
find_path(KESTREL_ROSBAG_STD_MSGS_INCLUDE_DIR NAMES std_msgs/Float64.h)
find_path(KESTREL_ROSBAG_CONSOLE_BRIDGE_INCLUDE_DIR console_bridge/console.h)
# rosbag/bag.h includes <pluginlib/class_loader.hpp>; Debian installs pluginlib
# (and what it includes) one folder deeper, e.g. /usr/include/pluginlib/pluginlib/.
find_path(KESTREL_ROSBAG_PLUGINLIB_INCLUDE_DIR pluginlib/class_loader.hpp PATH_SUFFIXES pluginlib)
find_path(KESTREL_ROSBAG_CLASS_LOADER_INCLUDE_DIR class_loader/class_loader.hpp PATH_SUFFIXES class_loader)
find_path(KESTREL_ROSBAG_RCUTILS_INCLUDE_DIR rcutils/types.h PATH_SUFFIXES rcutils)
find_path(KESTREL_ROSBAG_RCPPUTILS_INCLUDE_DIR rcpputils/shared_library.hpp PATH_SUFFIXES rcpputils)
find_path(KESTREL_ROSBAG_AMENT_INDEX_INCLUDE_DIR ament_index_cpp/get_package_prefix.hpp PATH_SUFFIXES ament_index_cpp)
find_library(KESTREL_ROSBAG_STORAGE_LIBRARY rosbag_storage)
find_library(KESTREL_ROSBAG_SERIALIZATION_LIBRARY roscpp_serialization)
find_library(KESTREL_ROSBAG_ROSTIME_LIBRARY rostime)
find_library(KESTREL_ROSBAG_CPP_COMMON_LIBRARY cpp_common)
find_library(KESTREL_ROSBAG_CONSOLE_BRIDGE_LIBRARY console_bridge)

set(_rosbag_required
  KESTREL_ROSBAG_INCLUDE_DIR KESTREL_ROSBAG_ROSTIME_INCLUDE_DIR KESTREL_ROSBAG_MSGS_INCLUDE_DIR
  KESTREL_ROSBAG_NAV_MSGS_INCLUDE_DIR KESTREL_ROSBAG_GEOMETRY_MSGS_INCLUDE_DIR KESTREL_ROSBAG_STD_MSGS_INCLUDE_DIR
  KESTREL_ROSBAG_CONSOLE_BRIDGE_INCLUDE_DIR KESTREL_ROSBAG_PLUGINLIB_INCLUDE_DIR
  KESTREL_ROSBAG_CLASS_LOADER_INCLUDE_DIR KESTREL_ROSBAG_RCUTILS_INCLUDE_DIR KESTREL_ROSBAG_RCPPUTILS_INCLUDE_DIR
  KESTREL_ROSBAG_AMENT_INDEX_INCLUDE_DIR
  KESTREL_ROSBAG_STORAGE_LIBRARY KESTREL_ROSBAG_SERIALIZATION_LIBRARY KESTREL_ROSBAG_ROSTIME_LIBRARY
  KESTREL_ROSBAG_CPP_COMMON_LIBRARY KESTREL_ROSBAG_CONSOLE_BRIDGE_LIBRARY)
set(_rosbag_missing "")
foreach(v IN LISTS _rosbag_required)
  if(NOT ${v})
    list(APPEND _rosbag_missing ${v})
  endif()
endforeach()
if(_rosbag_missing)
  message(STATUS "Kestrel: rosbag data source NOT built (not found: ${_rosbag_missing}); "
                 "install librosbag-storage-dev libroscpp-core-dev libstd-msgs-dev libgeometry-msgs-dev "
                 "libsensor-msgs-dev libnav-msgs-dev (scripts/install-deps.sh) to build it")
  set(KESTREL_HAVE_ROSBAG OFF PARENT_SCOPE)
  return()
endif()
message(STATUS "Kestrel: rosbag data source enabled (${KESTREL_ROSBAG_STORAGE_LIBRARY})")
set(KESTREL_HAVE_ROSBAG ON PARENT_SCOPE)

# The ROS headers and libraries, for the plugin and its tests.
add_library(kestrel_rosbag_deps INTERFACE)
target_include_directories(kestrel_rosbag_deps SYSTEM INTERFACE
  ${KESTREL_ROSBAG_INCLUDE_DIR} ${KESTREL_ROSBAG_ROSTIME_INCLUDE_DIR} ${KESTREL_ROSBAG_MSGS_INCLUDE_DIR}
  ${KESTREL_ROSBAG_NAV_MSGS_INCLUDE_DIR} ${KESTREL_ROSBAG_GEOMETRY_MSGS_INCLUDE_DIR} ${KESTREL_ROSBAG_STD_MSGS_INCLUDE_DIR}
  ${KESTREL_ROSBAG_CONSOLE_BRIDGE_INCLUDE_DIR} ${KESTREL_ROSBAG_PLUGINLIB_INCLUDE_DIR}
  ${KESTREL_ROSBAG_CLASS_LOADER_INCLUDE_DIR} ${KESTREL_ROSBAG_RCUTILS_INCLUDE_DIR} ${KESTREL_ROSBAG_RCPPUTILS_INCLUDE_DIR}
  ${KESTREL_ROSBAG_AMENT_INDEX_INCLUDE_DIR})
target_link_libraries(kestrel_rosbag_deps INTERFACE
  ${KESTREL_ROSBAG_STORAGE_LIBRARY} ${KESTREL_ROSBAG_SERIALIZATION_LIBRARY} ${KESTREL_ROSBAG_ROSTIME_LIBRARY}
  ${KESTREL_ROSBAG_CPP_COMMON_LIBRARY} ${KESTREL_ROSBAG_CONSOLE_BRIDGE_LIBRARY})

kestrel_add_plugin(rosbag_source SOURCES rosbag_source.cpp bag_format_check.cpp ros_messages.cpp plugin.cpp
  LIBRARIES kestrel_rosbag_deps kestrel_ros_common)

# kestrel-ros1-to-ros2: a ROS1 bag's supported topics as a ROS 2 bag folder (the ROS1 wire
# format read into the ROS 2 message structs of kestrel_rosbag2_io, written as CDR).
add_executable(kestrel_ros1_to_ros2 ros1_to_ros2.cpp ros_messages.cpp bag_format_check.cpp)
set_target_properties(kestrel_ros1_to_ros2 PROPERTIES OUTPUT_NAME kestrel-ros1-to-ros2
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(kestrel_ros1_to_ros2 PRIVATE kestrel_rosbag_deps kestrel_rosbag2_io kestrel CLI11::CLI11)
install(TARGETS kestrel_ros1_to_ros2 RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
