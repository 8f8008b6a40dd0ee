kestrel_add_plugin(hover SOURCES plugin.cpp)
