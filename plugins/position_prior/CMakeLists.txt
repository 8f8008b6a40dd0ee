kestrel_add_plugin(position_prior SOURCES position_residual.cpp plugin.cpp)
