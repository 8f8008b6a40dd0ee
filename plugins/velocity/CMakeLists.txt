kestrel_add_plugin(velocity SOURCES velocity_residual.cpp plugin.cpp)
