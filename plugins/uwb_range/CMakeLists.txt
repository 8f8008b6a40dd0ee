kestrel_add_plugin(uwb_range SOURCES range_residual.cpp plugin.cpp)
