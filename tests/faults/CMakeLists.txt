rt_test(test_faults SOURCES test_faults.cpp LIBS nlohmann_json::nlohmann_json LABELS e2e)
add_dependencies(test_faults roadside-tracker roadside-echo)
