include(GoogleTest)

add_subdirectory(test_plugins)
add_subdirectory(fuzz)

add_library(kestrel_test_support STATIC support/test_support.cpp support/small_solve.cpp support/open_source.cpp)
target_include_directories(kestrel_test_support PUBLIC support)
target_link_libraries(kestrel_test_support PUBLIC kestrel_internal)

# Paths the tests need, as compile definitions.
set(KESTREL_TEST_DEFINITIONS
  KESTREL_BIN="$<TARGET_FILE:kestrel_cli>"
  KESTREL_SIM_BIN="$<TARGET_FILE:kestrel_figure8_sim>"
  KESTREL_UAV_UGV_SIM_BIN="$<TARGET_FILE:kestrel_uav_ugv_sim>"
  KESTREL_LIB="$<TARGET_FILE:kestrel>"
  KESTREL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  KESTREL_BUNDLED_PLUGIN_DIR="${KESTREL_PLUGIN_BUILD_DIR}"
  KESTREL_TEST_PLUGIN_ROOT="${CMAKE_CURRENT_BINARY_DIR}/test_plugins")

# kestrel_test(<name> <sources>... [LIBS <libs>...] [INCLUDES <dirs>...] [DEPENDS <targets>...])
# DEPENDS replaces the default build dependencies (the command, the simulators and
# every bundled plugin) for a test that runs only some of them.
function(kestrel_test name)
  cmake_parse_arguments(ARG "" "" "LIBS;INCLUDES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE kestrel_internal kestrel_test_support GTest::gtest_main ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${ARG_INCLUDES})
  target_compile_definitions(${name} PRIVATE ${KESTREL_TEST_DEFINITIONS})
  if(ARG_DEPENDS)
    add_dependencies(${name} ${ARG_DEPENDS})
  else()
    add_dependencies(${name} kestrel_cli kestrel_figure8_sim kestrel_uav_ugv_sim test_plugins csv_source position_prior
      imu_preintegration uwb_range altimeter hover velocity orientation_prior gnss_position
      decimate outage time_window add_noise scale stationary_detector mat)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

kestrel_test(engine_tests
  engine/time_test.cpp
  engine/config_test.cpp
  engine/config_bounds_test.cpp
  engine/params_validation_test.cpp
  engine/params_file_test.cpp
  engine/state_cost_test.cpp
  engine/fixed_lag_test.cpp
  engine/plugin_loading_test.cpp
  engine/truth_metrics_test.cpp
  engine/trajectory_archive_test.cpp
  engine/envelope_cholesky_test.cpp
  engine/window_solver_test.cpp
  engine/latency_histogram_test.cpp
  engine/solution_health_test.cpp
  engine/frames_test.cpp
  engine/flag_agreement_test.cpp
  engine/variable_prior_test.cpp
  engine/variable_request_test.cpp
  engine/output_stage_test.cpp
  engine/value_bounds_test.cpp
  LIBS kestrel::testing kestrel_uav_ugv_sim_io)

# Plugin internals are tested by compiling the plugin's sources into the test.
set(PLUGIN_DIR ${PROJECT_SOURCE_DIR}/plugins)
kestrel_test(plugin_tests
  plugins/position_prior_test.cpp
  plugins/csv_source_test.cpp
  plugins/uwb_range_test.cpp
  plugins/altimeter_test.cpp
  plugins/hover_test.cpp
  plugins/velocity_test.cpp
  plugins/orientation_prior_test.cpp
  plugins/stream_processors_test.cpp
  ${PLUGIN_DIR}/position_prior/position_residual.cpp
  ${PLUGIN_DIR}/uwb_range/range_residual.cpp
  ${PLUGIN_DIR}/altimeter/altimeter_residual.cpp
  ${PLUGIN_DIR}/velocity/velocity_residual.cpp
  ${PLUGIN_DIR}/orientation_prior/orientation_residual.cpp
  LIBS kestrel::testing
  INCLUDES ${PLUGIN_DIR})

# The mat data source, against files written with libmatio.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED matio)
kestrel_test(mat_source_tests plugins/mat_source_test.cpp LIBS ${MATIO_LIBRARIES} ${CMAKE_DL_LIBS} INCLUDES ${MATIO_INCLUDE_DIRS})
target_link_directories(mat_source_tests PRIVATE ${MATIO_LIBRARY_DIRS})

# The rosbag data source (optional: only when plugins/rosbag_source was built).
if(TARGET rosbag_source)
  # The real bag of the regression test (robot_localization's test1.bag); skipped when absent.
  # shared/ sits beside the repository (on developer machines and in CI).
  find_file(KESTREL_ROSBAG_TEST1_BAG test1.bag
    PATHS ${PROJECT_SOURCE_DIR}/../shared/data/robot-localization-test1-bag/test
          /work/shared/data/robot-localization-test1-bag/test
    NO_DEFAULT_PATH DOC "robot_localization test1.bag, for the rosbag data source tests")
  kestrel_test(rosbag_tests
    plugins/rosbag_source_test.cpp
    plugins/bag_format_check_test.cpp
    ${PLUGIN_DIR}/rosbag_source/bag_format_check.cpp
    LIBS kestrel_rosbag_deps
    INCLUDES ${PLUGIN_DIR})
  add_dependencies(rosbag_tests rosbag_source rosbag2_source kestrel_ros1_to_ros2)
  target_compile_definitions(rosbag_tests PRIVATE
    KESTREL_ROSBAG_TEST1_BAG="${KESTREL_ROSBAG_TEST1_BAG}"
    KESTREL_ROS1_TO_ROS2_BIN="$<TARGET_FILE:kestrel_ros1_to_ros2>")
endif()

# The rosbag2 data source (always built: Debian's libsqlite3, libzstd, liblz4).
pkg_check_modules(KESTREL_TEST_SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(KESTREL_TEST_ZSTD REQUIRED IMPORTED_TARGET libzstd)
kestrel_test(rosbag2_tests plugins/rosbag2_source_test.cpp
  LIBS kestrel_rosbag2_io PkgConfig::KESTREL_TEST_SQLITE3 PkgConfig::KESTREL_TEST_ZSTD)
# Interoperability: bags written by npm's @mcap/core, @foxglove/rosmsg2-serialization and sql.js
# (tests/rosbag2/interop, installed into the build tree by `npm ci`), read bit-exactly.
# Skipped (77) without Node.js or the npm registry.
add_executable(rosbag2_interop_check rosbag2/interop_check.cpp)
set_target_properties(rosbag2_interop_check PROPERTIES OUTPUT_NAME rosbag2-interop-check)
target_link_libraries(rosbag2_interop_check PRIVATE kestrel_rosbag2_io kestrel_internal kestrel_test_support
  nlohmann_json::nlohmann_json)
target_compile_definitions(rosbag2_interop_check PRIVATE ${KESTREL_TEST_DEFINITIONS})
add_dependencies(rosbag2_interop_check rosbag2_source)
add_test(NAME rosbag2_interop
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/rosbag2/interop_test.sh ${CMAKE_BINARY_DIR}/rosbag2-interop-npm
          ${CMAKE_CURRENT_BINARY_DIR}/rosbag2-interop-bags $<TARGET_FILE:rosbag2_interop_check>)
set_tests_properties(rosbag2_interop PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)

# The simulator: the study's motion (HoverScenario, through kestrel_uav_ugv_sim_io),
# its sensor models, and its CSV and bag writers read back through the csv and
# rosbag sources (the bag half is skipped when the rosbag source is not built).
set(SIM_WRITERS_LIBS kestrel_uav_ugv_sim_io)
set(SIM_WRITERS_DEPENDS csv_source)
if(TARGET rosbag_source)
  list(APPEND SIM_WRITERS_LIBS kestrel_rosbag_deps)
  list(APPEND SIM_WRITERS_DEPENDS rosbag_source)
endif()
kestrel_test(sim_tests
  sim/hover_scenario_test.cpp
  sim/hover_scenario_repetition_test.cpp
  sim/long_scenario_test.cpp
  sim/sim_writers_test.cpp
  sim/simulator_test.cpp
  sim/study_scenario_reference_test.cpp
  LIBS ${SIM_WRITERS_LIBS}
  DEPENDS ${SIM_WRITERS_DEPENDS})
if(TARGET rosbag_source)
  target_compile_definitions(sim_tests PRIVATE KESTREL_TEST_HAVE_ROSBAG=1)
endif()

kestrel_test(imu_preintegration_tests
  imu_preintegration/preintegration_test.cpp
  imu_preintegration/imu_factor_test.cpp
  imu_preintegration/covariance_monte_carlo_test.cpp
  imu_preintegration/scenario_test.cpp
  imu_preintegration/imu_plausibility_test.cpp
  imu_preintegration/imu_mounting_test.cpp
  ${PLUGIN_DIR}/imu_preintegration/preintegration.cpp
  ${PLUGIN_DIR}/imu_preintegration/imu_factor.cpp
  ${PLUGIN_DIR}/imu_preintegration/imu_motion_model.cpp
  ${PLUGIN_DIR}/imu_preintegration/imu_mounting.cpp
  ${PLUGIN_DIR}/imu_preintegration/imu_plausibility.cpp
  LIBS kestrel::testing
  INCLUDES ${PLUGIN_DIR})

# Experiment files, sweeps and the paired statistics of the tables.
kestrel_test(experiment_tests
  experiment/paired_statistics_test.cpp
  experiment/sweep_test.cpp
  LIBS kestrel_experiment
  DEPENDS kestrel_cli)

kestrel_test(e2e_tests
  e2e/figure8_pipeline_test.cpp
  e2e/config_errors_test.cpp
  e2e/cli_test.cpp
  e2e/association_test.cpp
  e2e/study_factor_errors_test.cpp
  e2e/gate_test.cpp
  e2e/study_factors_test.cpp
  e2e/anchor_ranges_test.cpp
  e2e/experiment_test.cpp
  e2e/output_folder_test.cpp
  e2e/simulate_cli_test.cpp
  e2e/estimators_test.cpp
  e2e/sparse_fixes_test.cpp
  e2e/datasets_test.cpp
  e2e/gnss_test.cpp
  e2e/streams_test.cpp
  e2e/start_and_truth_test.cpp
  e2e/variables_test.cpp
  LIBS nlohmann_json::nlohmann_json ${GEOGRAPHICLIB_LIBRARY}
  INCLUDES ${GEOGRAPHICLIB_INCLUDE_DIR})

# The SDK: install, then build and test the out-of-tree examples against it.
add_test(NAME sdk_out_of_tree_examples
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sdk/out_of_tree_examples.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/sdk_work)
set_tests_properties(sdk_out_of_tree_examples PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE RESOURCE_LOCK cmake_install)

add_test(NAME schema_validates_shipped_configs
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sdk/check_schema.sh $<TARGET_FILE:kestrel_cli> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/schema_work)

add_test(NAME figures_smoke
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sdk/figures_smoke.sh $<TARGET_FILE:kestrel_cli> $<TARGET_FILE:kestrel_uav_ugv_sim>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/figures_work)
set_tests_properties(figures_smoke PROPERTIES TIMEOUT 300)

# The Slurm backend on a single-node cluster started by the test (root, slurm-wlm, munge; skips otherwise).
add_test(NAME slurm_backend
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_backend.sh $<TARGET_FILE:kestrel_cli> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/slurm_work)
set_tests_properties(slurm_backend PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)

# docs/simulator.md's scenario reference equals kestrel-uav-ugv-sim --markdown.
add_test(NAME simulator_docs
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sdk/simulator_docs.sh $<TARGET_FILE:kestrel_uav_ugv_sim> ${PROJECT_SOURCE_DIR})
