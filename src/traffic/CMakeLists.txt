rt_library(rt_traffic SOURCES traffic_config.cpp traffic_measures.cpp DEPS rt_core)
