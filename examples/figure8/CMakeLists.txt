# The example data generator (also used by the end-to-end tests).
add_executable(kestrel_figure8_sim simulate_figure8.cpp)
set_target_properties(kestrel_figure8_sim PROPERTIES OUTPUT_NAME kestrel-figure8-sim
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# kestrel::testing: the flight is SmoothScenario::Figure8 (kestrel/testing/scenario.hpp).
target_link_libraries(kestrel_figure8_sim PRIVATE kestrel kestrel::testing CLI11::CLI11)
install(TARGETS kestrel_figure8_sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
