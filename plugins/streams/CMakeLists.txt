# Stream processors (role stream_processor, docs/pipeline.md "streams"): one plugin each.
kestrel_add_plugin(decimate SOURCES decimate.cpp)
kestrel_add_plugin(outage SOURCES outage.cpp)
kestrel_add_plugin(time_window SOURCES time_window.cpp)
kestrel_add_plugin(add_noise SOURCES add_noise.cpp)
kestrel_add_plugin(scale SOURCES scale.cpp)
kestrel_add_plugin(stationary_detector SOURCES stationary_detector.cpp)
