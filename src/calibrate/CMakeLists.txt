# Levelling: the mounting's height, roll and pitch from the ground the sensor
# sees (roadside-calibrate, the daemon's mounting.auto). Links only the core.
rt_library(rt_calibrate SOURCES ground_fit.cpp DEPS rt_core Eigen3::Eigen)
