# Geodetic fixes (latitude, longitude, altitude) to a local ENU or NED frame with
# Debian's GeographicLib (libgeographiclib-dev); the residual is position_prior's.
find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/LocalCartesian.hpp)
find_library(GEOGRAPHICLIB_LIBRARY NAMES GeographicLib Geographic)
if(NOT GEOGRAPHICLIB_INCLUDE_DIR OR NOT GEOGRAPHICLIB_LIBRARY)
  message(FATAL_ERROR "Kestrel: GeographicLib not found (plugins/gnss_position needs it): "
                      "apt-get install libgeographiclib-dev, or run scripts/install-deps.sh")
endif()
kestrel_add_plugin(gnss_position SOURCES plugin.cpp ../position_prior/position_residual.cpp)
target_include_directories(gnss_position PRIVATE ${GEOGRAPHICLIB_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(gnss_position PRIVATE ${GEOGRAPHICLIB_LIBRARY})
