# An out-of-tree data-source plugin, built against an installed Kestrel:
#   cmake -S examples/jsonl_source -B build-jsonl -DCMAKE_PREFIX_PATH=<kestrel prefix>
cmake_minimum_required(VERSION 3.18)
project(jsonl_source LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Kestrel 0.1 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

kestrel_add_plugin(jsonl_source SOURCES jsonl_source.cpp LIBRARIES nlohmann_json::nlohmann_json)

enable_testing()
# Runs the bundled pipeline on the bundled sample log.
add_test(NAME jsonl_pipeline
  COMMAND ${CMAKE_COMMAND} -E env KESTREL_PLUGIN_PATH=$<TARGET_FILE_DIR:jsonl_source>
    ${KESTREL_EXECUTABLE} run ${CMAKE_CURRENT_SOURCE_DIR}/pipeline.yaml -o ${CMAKE_CURRENT_BINARY_DIR}/run)
set_tests_properties(jsonl_pipeline PROPERTIES PASS_REGULAR_EXPRESSION "summary.json")
