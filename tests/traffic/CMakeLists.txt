rt_test(test_traffic SOURCES test_traffic_measures.cpp test_traffic_config.cpp LIBS rt_traffic rt_config LABELS unit)
rt_test(test_traffic_alloc SOURCES test_traffic_alloc.cpp LIBS rt_traffic LABELS unit)
