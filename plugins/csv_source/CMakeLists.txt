kestrel_add_plugin(csv_source SOURCES csv_source.cpp csv_topic_reader.cpp csv_units.cpp plugin.cpp)
