# What the ROS1 ("rosbag") and ROS 2 ("rosbag2") data sources share: the message
# -> measurement conversion table (a template over each source's message
# classes), the streams' configuration, checks and bounded reordering, and the
# parameters and their documentation. No ROS dependency; linked into both plugins.
add_library(kestrel_ros_common STATIC ros_conversions.cpp ros_streams.cpp ros_source_schema.cpp bag_kind.cpp)
set_target_properties(kestrel_ros_common PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(kestrel_ros_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kestrel_ros_common PUBLIC kestrel)
