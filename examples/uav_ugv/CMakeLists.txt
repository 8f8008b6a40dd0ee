# The synthetic UAV + UGV hover data set generator (used by the end-to-end tests
# of the study's factors).

# The study's motion (HoverScenario: the UGV's eight, the UAV's take-off, follow,
# hovers and catch-ups, with analytic truth). Not in libkestrel: the engine knows
# no particular motion. Linked by the simulator and by tests/sim.
add_library(kestrel_uav_ugv_motion STATIC hover_scenario.cpp)
target_include_directories(kestrel_uav_ugv_motion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kestrel_uav_ugv_motion PUBLIC kestrel kestrel::testing)

# Its scenario schema, sensor models and output writers (CSV and ROS 2 bags always; ROS1 bag when plugins/rosbag_source found
# librosbag_storage, which sets KESTREL_HAVE_ROSBAG: plugins/ is added before
# examples/ in the top CMakeLists.txt). Also linked by tests/sim.
add_library(kestrel_uav_ugv_sim_io STATIC sim_streams.cpp csv_writer.cpp bag_writer.cpp bag2_writer.cpp
  scenario_spec.cpp sensor_models.cpp)
target_include_directories(kestrel_uav_ugv_sim_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# kestrel_internal: io/atomic_file.hpp (WriteFileAtomically, exported by libkestrel).
target_link_libraries(kestrel_uav_ugv_sim_io PUBLIC kestrel kestrel_uav_ugv_motion PRIVATE kestrel_internal kestrel_rosbag2_io)
if(KESTREL_HAVE_ROSBAG AND TARGET kestrel_rosbag_deps)
  target_compile_definitions(kestrel_uav_ugv_sim_io PRIVATE KESTREL_SIM_WITH_ROSBAG=1)
  target_link_libraries(kestrel_uav_ugv_sim_io PRIVATE kestrel_rosbag_deps)
  message(STATUS "Kestrel: kestrel-uav-ugv-sim can write ROS bags")
else()
  message(STATUS "Kestrel: kestrel-uav-ugv-sim built without ROS bag output (no librosbag_storage)")
endif()

add_executable(kestrel_uav_ugv_sim simulate_uav_ugv.cpp)
set_target_properties(kestrel_uav_ugv_sim PROPERTIES OUTPUT_NAME kestrel-uav-ugv-sim
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(kestrel_uav_ugv_sim PRIVATE kestrel_uav_ugv_sim_io kestrel kestrel_internal CLI11::CLI11)
install(TARGETS kestrel_uav_ugv_sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
