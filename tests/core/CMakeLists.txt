rt_test(test_core SOURCES test_point_cloud.cpp test_relative_motion.cpp LIBS rt_core LABELS unit)
