# MATLAB .mat files (v5 and v7.3) through Debian's libmatio (libmatio-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO matio)
if(NOT MATIO_FOUND)
  message(FATAL_ERROR "Kestrel: libmatio not found (plugins/mat_source needs it): "
                      "apt-get install libmatio-dev, or run scripts/install-deps.sh")
endif()
# The reader links libmatio (and through HDF5 about 40 more libraries) in its own
# library, mat.d/mat_reader.so beside the plugin, loaded only when a pipeline
# opens a .mat file (reader_loader.hpp): loading every plugin stays cheap. The
# plugin folder is scanned without descending, so mat.d is not taken for a plugin.
add_library(mat_reader MODULE mat_source.cpp)
target_link_libraries(mat_reader PRIVATE kestrel ${MATIO_LIBRARIES})
target_include_directories(mat_reader PRIVATE ${MATIO_INCLUDE_DIRS})
target_link_directories(mat_reader PRIVATE ${MATIO_LIBRARY_DIRS})
set_target_properties(mat_reader PROPERTIES
  PREFIX ""
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${KESTREL_PLUGIN_BUILD_DIR}/mat.d
  INSTALL_RPATH "$ORIGIN/../../..")
install(TARGETS mat_reader LIBRARY DESTINATION ${KESTREL_PLUGIN_INSTALL_DIR}/mat.d)
kestrel_add_plugin(mat SOURCES plugin.cpp reader_loader.cpp LIBRARIES Boost::filesystem ${CMAKE_DL_LIBS})
add_dependencies(mat mat_reader)
