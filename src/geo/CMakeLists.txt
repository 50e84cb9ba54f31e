rt_library(rt_geo SOURCES georeferencer.cpp DEPS rt_core GeographicLib::GeographicLib)
