rt_test(test_core SOURCES test_point_cloud.cpp LIBS rt_core LABELS unit)
