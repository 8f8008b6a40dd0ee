# The engine library (libkestrel.so): everything that knows no sensor, and
# nothing else (the test helpers are kestrel_testing, below; the study's motion is
# beside its simulator, examples/uav_ugv).
add_library(kestrel SHARED
  src/core/error.cpp
  src/core/flag_signal.cpp
  src/core/measurement_types.cpp
  src/core/nav_state.cpp
  src/core/params.cpp
  src/core/so3.cpp
  src/core/time.cpp
  src/core/variable.cpp
  src/config/config_node.cpp
  src/config/validate.cpp
  src/config/params_file.cpp
  src/pipeline/pipeline.cpp
  src/pipeline/frames.cpp
  src/pipeline/variables.cpp
  src/pipeline/json_schema.cpp
  src/plugins/plugin_registry.cpp
  src/graph/graph.cpp
  src/graph/right_quaternion_manifold.cpp
  src/graph/state_blocks.cpp
  src/graph/state_cost.cpp
  src/graph/variable_prior.cpp
  src/estimation/batch_estimator.cpp
  src/estimation/batch_smoother.cpp
  src/estimation/estimator.cpp
  src/estimation/fixed_lag_estimator.cpp
  src/estimation/fixed_lag_smoother.cpp
  src/estimation/marginalization.cpp
  src/estimation/session.cpp
  src/estimation/session_association.cpp
  src/estimation/session_initial_values.cpp
  src/estimation/solution_health.cpp
  src/estimation/solve_report.cpp
  src/estimation/envelope_cholesky.cpp
  src/estimation/window_solver.cpp
  src/estimation/state_prior.cpp
  src/evaluation/flag_agreement.cpp
  src/evaluation/trajectory_metrics.cpp
  src/evaluation/truth_track.cpp
  src/io/atomic_file.cpp
  src/io/output_lock.cpp
  src/io/output_stage.cpp
  src/io/pipeline_run.cpp
  src/io/run_outputs.cpp
  src/io/trajectory_archive.cpp
  src/util/find_program.cpp
)
add_library(kestrel::kestrel ALIAS kestrel)
# The bundled plugins are found at <libdir>/kestrel/plugins beside libkestrel.so,
# and the programs at <prefix>/<bindir>, in the build tree and in the install
# tree alike (whatever program loaded the engine: the command, Python).
set_source_files_properties(src/util/find_program.cpp PROPERTIES
  COMPILE_DEFINITIONS "KESTREL_LIBDIR=\"${CMAKE_INSTALL_LIBDIR}\";KESTREL_BINDIR=\"${CMAKE_INSTALL_BINDIR}\"")
target_include_directories(kestrel
  PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(kestrel
  PUBLIC Eigen3::Eigen Boost::headers
  PRIVATE Ceres::ceres yaml-cpp Boost::filesystem nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
set_target_properties(kestrel PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  INSTALL_RPATH "$ORIGIN")

# The test helpers shipped with the SDK (libkestrel_testing.so, kestrel::testing):
# Jacobian checks and synthetic scenarios (include/kestrel/testing/), for the tests
# of plugins in and out of tree. No test framework: they return results to assert on.
add_library(kestrel_testing SHARED
  src/testing/jacobian_check.cpp
  src/testing/scenario.cpp
)
add_library(kestrel::testing ALIAS kestrel_testing)
target_link_libraries(kestrel_testing PUBLIC kestrel)
set_target_properties(kestrel_testing PROPERTIES
  EXPORT_NAME testing
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  INSTALL_RPATH "$ORIGIN")

# Internal headers for the command and the tests (not installed).
add_library(kestrel_internal INTERFACE)
target_include_directories(kestrel_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(kestrel_internal INTERFACE kestrel Ceres::ceres yaml-cpp)

# `kestrel experiment`: experiment files, sweeps, the local and Slurm backends,
# tables and paired statistics (a static library for the command and its tests).
add_library(kestrel_experiment STATIC
  src/experiment/experiment_config.cpp
  src/experiment/experiment_runner.cpp
  src/experiment/experiment_tables.cpp
  src/experiment/paired_statistics.cpp
  src/experiment/process_pool.cpp
  src/experiment/scenario_file.cpp
  src/experiment/slurm_backend.cpp
  src/experiment/sweep.cpp
)
target_link_libraries(kestrel_experiment PUBLIC kestrel_internal nlohmann_json::nlohmann_json Boost::headers)

add_executable(kestrel_cli
  src/cli/main.cpp
  src/cli/run_command.cpp
  src/cli/plugins_command.cpp
  src/cli/schema_command.cpp
  src/cli/simulate_command.cpp
)
set_target_properties(kestrel_cli PROPERTIES OUTPUT_NAME kestrel INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE KESTREL_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT KESTREL_GIT_REVISION)
  set(KESTREL_GIT_REVISION unknown)
endif()
foreach(t kestrel_cli kestrel_experiment)
  target_compile_definitions(${t} PRIVATE KESTREL_VERSION="${PROJECT_VERSION}"
    KESTREL_GIT_REVISION="${KESTREL_GIT_REVISION}" KESTREL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
target_link_libraries(kestrel_cli PRIVATE kestrel_experiment kestrel_internal CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json Boost::filesystem)

set_target_properties(kestrel PROPERTIES EXPORT_NAME kestrel)
install(TARGETS kestrel kestrel_testing EXPORT KestrelTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS kestrel_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/kestrel DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/kestrel_figures.py DESTINATION ${CMAKE_INSTALL_DATADIR}/kestrel OPTIONAL)
