rt_library(rt_track SOURCES tracker.cpp DEPS rt_core rt_detect Eigen3::Eigen)
