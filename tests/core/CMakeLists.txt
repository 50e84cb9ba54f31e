rt_test(test_core SOURCES test_point_cloud.cpp test_relative_motion.cpp test_portable_math.cpp LIBS rt_core LABELS unit)
