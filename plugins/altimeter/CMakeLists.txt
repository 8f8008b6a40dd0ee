kestrel_add_plugin(altimeter SOURCES altimeter_residual.cpp plugin.cpp)
