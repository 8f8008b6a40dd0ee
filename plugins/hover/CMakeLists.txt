kestrel_add_plugin(hover SOURCES hover_residual.cpp plugin.cpp)
