rt_test(test_traffic SOURCES test_traffic_measures.cpp test_traffic_config.cpp LIBS rt_traffic rt_config LABELS unit)
# Counting allocations replaces operator new, which the sanitizers own: the
# allocation tests are built without them (the release pass runs them).
if(NOT RT_SANITIZE)
  rt_test(test_traffic_alloc SOURCES test_traffic_alloc.cpp LIBS rt_traffic LABELS unit)
endif()
