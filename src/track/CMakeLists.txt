rt_library(rt_track
  SOURCES tracker.cpp kalman_filter.cpp dimension_estimator.cpp existence.cpp classifier.cpp
          hungarian.cpp static_map.cpp learned_lanes.cpp held_tracks.cpp
  DEPS rt_core rt_detect Eigen3::Eigen)
