rt_test(test_daemon_e2e SOURCES test_daemon_e2e.cpp LIBS nlohmann_json::nlohmann_json LABELS e2e)
rt_test(test_sd_notify SOURCES test_sd_notify.cpp LIBS nlohmann_json::nlohmann_json LABELS e2e)
add_dependencies(test_daemon_e2e roadside-tracker roadside-echo)
add_dependencies(test_sd_notify roadside-tracker)
