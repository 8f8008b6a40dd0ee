# Fuzz targets (docs/reliability.md). With KESTREL_FUZZ=ON (clang; scripts/fuzz.sh)
# each is a libFuzzer binary fuzz_<target>; otherwise each is built with
# replay_main.cpp as fuzz_<target>_replay and ctest replays its stored corpus.
set(KESTREL_FUZZ_TARGETS pipeline csv bag mcap experiment)
set(fuzz_sources_experiment
  ${PROJECT_SOURCE_DIR}/engine/src/experiment/experiment_config.cpp
  ${PROJECT_SOURCE_DIR}/engine/src/experiment/scenario_file.cpp
  ${PROJECT_SOURCE_DIR}/engine/src/experiment/sweep.cpp)

add_library(kestrel_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(kestrel_fuzz_support PUBLIC kestrel_internal)

foreach(t ${KESTREL_FUZZ_TARGETS})
  set(plugins csv_source)
  if(t STREQUAL "bag")
    if(NOT TARGET rosbag_source)
      continue()
    endif()
    set(plugins rosbag_source)
  elseif(t STREQUAL "mcap")
    set(plugins rosbag2_source)
  elseif(t STREQUAL "pipeline" OR t STREQUAL "experiment")
    set(plugins csv_source position_prior imu_preintegration uwb_range altimeter hover velocity
      orientation_prior gnss_position decimate outage time_window add_noise scale stationary_detector mat
      rosbag2_source)
    if(TARGET rosbag_source)
      list(APPEND plugins rosbag_source)
    endif()
  endif()
  if(KESTREL_FUZZ)
    set(name fuzz_${t})
    add_executable(${name} ${t}_fuzz.cpp ${fuzz_sources_${t}})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    set(name fuzz_${t}_replay)
    add_executable(${name} ${t}_fuzz.cpp replay_main.cpp ${fuzz_sources_${t}})
    add_test(NAME fuzz_replay_${t}
      COMMAND ${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
    set_tests_properties(fuzz_replay_${t} PROPERTIES TIMEOUT 600)
  endif()
  target_link_libraries(${name} PRIVATE kestrel_fuzz_support)
  add_dependencies(${name} ${plugins})
endforeach()
