# Data source "rosbag2": ROS 2 bags (MCAP and SQLite storage, CDR messages),
# with Debian's libsqlite3, libzstd, liblz4 and zlib (CRCs). Everything but the
# plugin itself is the static library kestrel_rosbag2_io (storage readers and
# writers, CDR, the message structs), which the simulator links to write ROS 2
# bags and the tests link to write and inspect them.
find_package(PkgConfig REQUIRED)
pkg_check_modules(KESTREL_SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(KESTREL_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(KESTREL_LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(ZLIB REQUIRED)

add_library(kestrel_rosbag2_io STATIC decompress.cpp mcap_reader.cpp mcap_writer.cpp sqlite_storage.cpp bag2.cpp ros2_messages.cpp ros2_definition.cpp)
set_target_properties(kestrel_rosbag2_io PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(kestrel_rosbag2_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kestrel_rosbag2_io PUBLIC kestrel kestrel_ros_common
  PRIVATE PkgConfig::KESTREL_SQLITE3 PkgConfig::KESTREL_ZSTD PkgConfig::KESTREL_LZ4 ZLIB::ZLIB yaml-cpp)

kestrel_add_plugin(rosbag2_source SOURCES rosbag2_source.cpp plugin.cpp LIBRARIES kestrel_rosbag2_io)
