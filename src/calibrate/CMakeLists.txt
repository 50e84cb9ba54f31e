# Levelling: the mounting's height, roll and pitch from the ground the sensor
# sees (roadside-calibrate, the daemon's mounting.auto). Links only the core.
rt_library(rt_calibrate SOURCES ground_fit.cpp DEPS rt_core Eigen3::Eigen)
# The reading loop over a frame source, shared by the tool and the daemon.
rt_library(rt_calibrate_source SOURCES level_source.cpp DEPS rt_calibrate rt_ingest)
