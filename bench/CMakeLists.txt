# Micro-benchmarks (Google Benchmark, Debian libbenchmark-dev). Built by default
# when the package is present; run by scripts/bench.sh, never by the test suite.
# docs/performance.md has the figures.
# The data sources' read throughput on one recording (a bench command that prints a table;
# scripts/bench-bags.sh): the rosbag2 source against the ROS1 rosbag source.
add_executable(kestrel_bench_bag_read bag_read_bench.cpp)
target_link_libraries(kestrel_bench_bag_read PRIVATE kestrel_rosbag2_io kestrel_internal)
add_dependencies(kestrel_bench_bag_read rosbag2_source)

find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(WARNING "Kestrel: Google Benchmark not found (Debian package libbenchmark-dev; "
    "scripts/install-deps.sh installs it): the micro-benchmarks (kestrel_bench_*) are not built. "
    "Everything else builds as usual.")
  return()
endif()
message(STATUS "Kestrel: Google Benchmark ${benchmark_VERSION}: building kestrel_bench_preintegration, kestrel_bench_window_factorization")

# Plugin internals are benchmarked by compiling the plugin's source in, as the
# plugin tests do (tests/CMakeLists.txt).
set(KESTREL_BENCH_PLUGIN_DIR ${PROJECT_SOURCE_DIR}/plugins)
add_executable(kestrel_bench_preintegration
  preintegration_bench.cpp
  ${KESTREL_BENCH_PLUGIN_DIR}/imu_preintegration/preintegration.cpp)
target_include_directories(kestrel_bench_preintegration PRIVATE ${KESTREL_BENCH_PLUGIN_DIR})
target_link_libraries(kestrel_bench_preintegration PRIVATE kestrel benchmark::benchmark)

# The fixed-lag window's factorisation against Eigen's simplicial sparse LDL^T
# on a matrix of the study window's shape (engine internals: kestrel_internal).
add_executable(kestrel_bench_window_factorization window_factorization_bench.cpp)
target_link_libraries(kestrel_bench_window_factorization PRIVATE kestrel_internal benchmark::benchmark)
