cmake_minimum_required(VERSION 3.18)
project(Kestrel VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(KESTREL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(KESTREL_BUILD_BENCHMARKS "Build the micro-benchmarks (needs Google Benchmark: libbenchmark-dev)" ON)
option(KESTREL_FUZZ "Build the fuzz targets as libFuzzer binaries (clang; scripts/fuzz.sh)" OFF)

include(GNUInstallDirs)
# Build tree mirrors the install tree: bin/kestrel, lib/libkestrel.so,
# lib/kestrel/plugins/*.so. The engine finds its bundled plugins relative to
# its own library (libkestrel.so), so the same rule works in both, and in any
# program that loads the engine (the Python module, python/).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(KESTREL_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/kestrel/plugins)
set(KESTREL_PLUGIN_BUILD_DIR ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/kestrel/plugins)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Boost 1.71 REQUIRED COMPONENTS filesystem)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(KestrelPlugin)

add_subdirectory(engine)
add_subdirectory(plugins)
add_subdirectory(examples/figure8)
add_subdirectory(examples/uav_ugv)
if(KESTREL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The SDK: find_package(Kestrel) gives kestrel::kestrel, kestrel::testing and kestrel_add_plugin().
include(CMakePackageConfigHelpers)
set(KESTREL_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Kestrel)
install(EXPORT KestrelTargets NAMESPACE kestrel:: DESTINATION ${KESTREL_CMAKE_INSTALL_DIR})
configure_package_config_file(cmake/KestrelConfig.cmake.in ${PROJECT_BINARY_DIR}/KestrelConfig.cmake
  INSTALL_DESTINATION ${KESTREL_CMAKE_INSTALL_DIR}
  PATH_VARS KESTREL_PLUGIN_INSTALL_DIR CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/KestrelConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/KestrelConfig.cmake ${PROJECT_BINARY_DIR}/KestrelConfigVersion.cmake
  cmake/KestrelPlugin.cmake DESTINATION ${KESTREL_CMAKE_INSTALL_DIR})

if(KESTREL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# The Python module (import kestrel, docs/python.md): after the tests, whose
# enable_testing() its tests need; skipped with a message without pybind11.
add_subdirectory(python)
