# MATLAB .mat files (v5 and v7.3) through Debian's libmatio (libmatio-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO matio)
if(NOT MATIO_FOUND)
  message(FATAL_ERROR "Kestrel: libmatio not found (plugins/mat_source needs it): "
                      "apt-get install libmatio-dev, or run scripts/install-deps.sh")
endif()
kestrel_add_plugin(mat SOURCES mat_source.cpp plugin.cpp)
target_include_directories(mat PRIVATE ${MATIO_INCLUDE_DIRS})
target_link_directories(mat PRIVATE ${MATIO_LIBRARY_DIRS})
target_link_libraries(mat PRIVATE ${MATIO_LIBRARIES})
