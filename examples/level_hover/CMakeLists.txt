# An out-of-tree Kestrel plugin, built against an installed Kestrel:
#   cmake -S examples/level_hover -B build-level -DCMAKE_PREFIX_PATH=<kestrel prefix>
#   cmake --build build-level && ctest --test-dir build-level
cmake_minimum_required(VERSION 3.18)
project(level_hover LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Kestrel 0.1 REQUIRED)

kestrel_add_plugin(level_hover SOURCES level_residual.cpp plugin.cpp)

enable_testing()
find_package(GTest REQUIRED)
add_executable(level_hover_tests tests/level_residual_test.cpp level_residual.cpp)
target_include_directories(level_hover_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# kestrel::testing: CheckJacobians, RandomState (kestrel/testing/jacobian_check.hpp).
target_link_libraries(level_hover_tests PRIVATE kestrel::kestrel kestrel::testing GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(level_hover_tests)

# The example pipeline on simulated UAV+UGV data with hover intervals.
find_program(KESTREL_UAV_UGV_SIM kestrel-uav-ugv-sim HINTS ${KESTREL_BIN_DIR} NO_DEFAULT_PATH)
if(KESTREL_UAV_UGV_SIM)
  add_test(NAME level_hover_pipeline
    COMMAND ${CMAKE_COMMAND} -E env KESTREL_PLUGIN_PATH=$<TARGET_FILE_DIR:level_hover>
      ${CMAKE_CURRENT_SOURCE_DIR}/run_pipeline.sh ${KESTREL_EXECUTABLE} ${KESTREL_UAV_UGV_SIM}
      ${CMAKE_CURRENT_BINARY_DIR}/pipeline_run)
endif()
