# The synthetic UAV + UGV hover data set generator (used by the end-to-end tests
# of the study's factors).
add_executable(kestrel_uav_ugv_sim simulate_uav_ugv.cpp)
set_target_properties(kestrel_uav_ugv_sim PROPERTIES OUTPUT_NAME kestrel-uav-ugv-sim
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(kestrel_uav_ugv_sim PRIVATE kestrel CLI11::CLI11)
install(TARGETS kestrel_uav_ugv_sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
