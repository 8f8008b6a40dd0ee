# Plugins built by the tests, each into its own folder outside the bundled
# plugin folder, so the engine's own search never sees them.
set(TEST_PLUGIN_ROOT ${CMAKE_CURRENT_BINARY_DIR})
kestrel_add_plugin(test_constant_position SOURCES constant_position/constant_position.cpp
  OUTPUT_DIRECTORY ${TEST_PLUGIN_ROOT}/good NO_INSTALL)
kestrel_add_plugin(test_bad_version SOURCES bad_version/bad_version.cpp
  OUTPUT_DIRECTORY ${TEST_PLUGIN_ROOT}/bad_version NO_INSTALL)
add_library(test_not_a_plugin MODULE not_a_plugin/not_a_plugin.cpp)
set_target_properties(test_not_a_plugin PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${TEST_PLUGIN_ROOT}/not_a_plugin)
# A second library that defines a plugin name already bundled.
kestrel_add_plugin(test_duplicate_position_prior
  SOURCES ${PROJECT_SOURCE_DIR}/plugins/position_prior/position_residual.cpp
          ${PROJECT_SOURCE_DIR}/plugins/position_prior/plugin.cpp
  OUTPUT_DIRECTORY ${TEST_PLUGIN_ROOT}/duplicate NO_INSTALL)
add_custom_target(test_plugins DEPENDS test_constant_position test_bad_version test_not_a_plugin
  test_duplicate_position_prior)
