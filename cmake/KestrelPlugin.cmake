# kestrel_add_plugin(<name> SOURCES <src>... [LIBRARIES <lib>...] [OUTPUT_DIRECTORY <dir>] [NO_INSTALL])
#
# Builds a Kestrel plugin: a MODULE library named <name>.so with hidden
# visibility (only the KESTREL_PLUGIN symbols are exported), linked against the
# engine library, placed in the plugin folder the engine searches last (or
# OUTPUT_DIRECTORY) and installed beside the bundled plugins.
# The same helper is installed with the SDK (find_package(Kestrel)); out of
# tree, the plugin lands in the project's build folder and installs into
# <prefix>/lib/kestrel/plugins (put that on KESTREL_PLUGIN_PATH or plugin_paths).
include(GNUInstallDirs)
function(kestrel_add_plugin name)
  cmake_parse_arguments(ARG "NO_INSTALL" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "kestrel_add_plugin(${name}): SOURCES is required")
  endif()
  add_library(${name} MODULE ${ARG_SOURCES})
  if(TARGET kestrel::kestrel)
    target_link_libraries(${name} PRIVATE kestrel::kestrel ${ARG_LIBRARIES})
  else()
    target_link_libraries(${name} PRIVATE kestrel ${ARG_LIBRARIES})
  endif()
  if(NOT ARG_OUTPUT_DIRECTORY)
    if(DEFINED KESTREL_PLUGIN_BUILD_DIR)
      set(ARG_OUTPUT_DIRECTORY ${KESTREL_PLUGIN_BUILD_DIR})
    else()
      set(ARG_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    endif()
  endif()
  set_target_properties(${name} PROPERTIES
    PREFIX ""
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY}
    INSTALL_RPATH "$ORIGIN/../..")
  if(NOT ARG_NO_INSTALL)
    if(DEFINED KESTREL_PLUGIN_INSTALL_DIR)
      install(TARGETS ${name} LIBRARY DESTINATION ${KESTREL_PLUGIN_INSTALL_DIR})
    else()
      install(TARGETS ${name} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/kestrel/plugins)
    endif()
  endif()
endfunction()
