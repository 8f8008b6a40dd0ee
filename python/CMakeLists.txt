# The Python module (`import kestrel`, docs/python.md): the compiled _kestrel
# (pybind11) and the pure-Python package around it. Built when pybind11 and
# the Python headers are found; otherwise skipped with a message.
#
# Build tree and install tree alike: <prefix>/lib/python3/dist-packages/kestrel/
# (the build folder's is build/lib/python3/dist-packages; put it on PYTHONPATH).
option(KESTREL_BUILD_PYTHON "Build the Python module (needs pybind11-dev and python3-dev)" ON)
if(NOT KESTREL_BUILD_PYTHON)
  message(STATUS "Kestrel: Python module disabled (KESTREL_BUILD_PYTHON=OFF)")
  return()
endif()

# The Debian interpreter, whose headers and numpy the module is for (another
# python3 may come first on PATH).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(NOT Python3_FOUND)
  message(STATUS "Kestrel: Python module not built: no Python headers for ${Python3_EXECUTABLE} (apt-get install python3-dev)")
  return()
endif()
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "Kestrel: Python module not built: pybind11 not found (apt-get install pybind11-dev)")
  return()
endif()

set(KESTREL_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where the kestrel package installs, relative to the prefix (put it on PYTHONPATH)")
set(KESTREL_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/lib/python3/dist-packages)
set(KESTREL_PYTHON_PACKAGE_BUILD_DIR ${KESTREL_PYTHON_BUILD_DIR}/kestrel)
message(STATUS "Kestrel: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}, pybind11 ${pybind11_VERSION}), "
               "in ${KESTREL_PYTHON_BUILD_DIR}")

# NO_EXTRAS: no LTO (slow links), visibility set below.
pybind11_add_module(kestrel_python MODULE NO_EXTRAS
  src/module.cpp
  src/errors.cpp
  src/experiment_binding.cpp
  src/pipeline_binding.cpp
  src/trajectory_arrays.cpp
)
file(RELATIVE_PATH KESTREL_PYTHON_TO_LIB ${CMAKE_INSTALL_PREFIX}/${KESTREL_PYTHON_INSTALL_DIR}/kestrel
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(kestrel_python PROPERTIES
  OUTPUT_NAME _kestrel
  LIBRARY_OUTPUT_DIRECTORY ${KESTREL_PYTHON_PACKAGE_BUILD_DIR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  INSTALL_RPATH "$ORIGIN/${KESTREL_PYTHON_TO_LIB}")
target_compile_definitions(kestrel_python PRIVATE KESTREL_VERSION="${PROJECT_VERSION}")
target_link_libraries(kestrel_python PRIVATE kestrel_experiment kestrel_internal)
# The module is of no use without the command (experiments run it) and the bundled plugins.
add_dependencies(kestrel_python kestrel_cli)

# The pure-Python part, copied beside the compiled module (re-copied when changed).
set(KESTREL_PYTHON_SOURCES __init__.py errors.py pipeline.py results.py experiment.py tables.py)
foreach(f ${KESTREL_PYTHON_SOURCES})
  configure_file(kestrel/${f} ${KESTREL_PYTHON_PACKAGE_BUILD_DIR}/${f} COPYONLY)
  install(FILES kestrel/${f} DESTINATION ${KESTREL_PYTHON_INSTALL_DIR}/kestrel)
endforeach()
install(TARGETS kestrel_python LIBRARY DESTINATION ${KESTREL_PYTHON_INSTALL_DIR}/kestrel)

# Tests: plain unittest with the Debian interpreter and the build's package.
if(KESTREL_BUILD_TESTS)
  set(KESTREL_PYTHON_TEST_ENV
    PYTHONPATH=${KESTREL_PYTHON_BUILD_DIR}
    PYTHONDONTWRITEBYTECODE=1
    MPLBACKEND=Agg
    KESTREL_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    KESTREL_BIN=$<TARGET_FILE:kestrel_cli>
    KESTREL_FIGURE8_SIM_BIN=$<TARGET_FILE:kestrel_figure8_sim>
    KESTREL_UAV_UGV_SIM_BIN=$<TARGET_FILE:kestrel_uav_ugv_sim>)
  foreach(t pipeline errors experiment)
    add_test(NAME python_${t}
      COMMAND ${Python3_EXECUTABLE} -m unittest -v test_${t}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tests/python)
    set_tests_properties(python_${t} PROPERTIES ENVIRONMENT "${KESTREL_PYTHON_TEST_ENV}" TIMEOUT 600)
  endforeach()
  # The installed module, from a fresh prefix (engine, plugins and command found there).
  add_test(NAME python_installed
    COMMAND ${PROJECT_SOURCE_DIR}/tests/python/installed_module.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/installed ${Python3_EXECUTABLE} $<TARGET_FILE:kestrel_figure8_sim>)
  set_tests_properties(python_installed PROPERTIES TIMEOUT 300 RESOURCE_LOCK cmake_install)
  # The notebook-style example, end to end (the paper experiment, two seeds,
  # all eight variants: 2.5 to 3.5 min on 2 cores), from an empty folder (no resume).
  set(KESTREL_PYTHON_EXAMPLE_OUT ${CMAKE_CURRENT_BINARY_DIR}/paper_experiment)
  add_test(NAME python_example_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${KESTREL_PYTHON_EXAMPLE_OUT})
  set_tests_properties(python_example_clean PROPERTIES FIXTURES_SETUP python_example)
  add_test(NAME python_example_paper_experiment
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/paper_experiment.py
            --output ${KESTREL_PYTHON_EXAMPLE_OUT} --jobs 2)
  set_tests_properties(python_example_paper_experiment PROPERTIES ENVIRONMENT "${KESTREL_PYTHON_TEST_ENV}"
    TIMEOUT 900 FIXTURES_REQUIRED python_example)
endif()
