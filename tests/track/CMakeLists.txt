rt_test(test_track
  SOURCES test_kalman.cpp test_dimension.cpp test_classifier.cpp test_existence.cpp test_hungarian.cpp
          test_static_map.cpp test_tracker.cpp test_tracker_motion.cpp test_tracker_fragments.cpp test_tracker_reid.cpp
          test_tracker_confirmation.cpp test_learned_lanes.cpp test_tracker_heading.cpp
          test_config_schema.cpp
  LIBS rt_track LABELS unit)
# Counting allocations replaces operator new, which the sanitizers own: the
# allocation tests are built without them (the release pass runs them).
if(NOT RT_SANITIZE)
  rt_test(test_observer_alloc SOURCES test_no_alloc.cpp LIBS rt_track rt_preprocess LABELS unit)
endif()
