rt_test(test_daemon_e2e SOURCES test_daemon_e2e.cpp LIBS nlohmann_json::nlohmann_json LABELS e2e)
rt_test(test_sd_notify SOURCES test_sd_notify.cpp LIBS nlohmann_json::nlohmann_json LABELS e2e)
add_dependencies(test_daemon_e2e roadside-tracker roadside-echo)
add_dependencies(test_sd_notify roadside-tracker)
rt_test(test_source_diagnosis SOURCES test_source_diagnosis.cpp LIBS nlohmann_json::nlohmann_json LABELS e2e)
add_dependencies(test_source_diagnosis roadside-tracker roadside-sim)
# tools/demo.sh exits 0 on Ctrl-C, after stopping the daemon cleanly.
add_test(NAME daemon.demo_sigint COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/demo_sigint.sh ${CMAKE_BINARY_DIR}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(daemon.demo_sigint PROPERTIES LABELS e2e TIMEOUT 120)
# The JSON-lines recording's writer thread (TSan runs the pipeline label).
rt_test(test_recording SOURCES test_recording.cpp LIBS rt_record LABELS pipeline)
rt_test(test_damaged_replay SOURCES test_damaged_replay.cpp LABELS e2e)
add_dependencies(test_damaged_replay roadside-tracker)
