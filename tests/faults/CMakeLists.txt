rt_test(test_faults SOURCES test_faults.cpp LIBS nlohmann_json::nlohmann_json LABELS e2e)
add_dependencies(test_faults roadside-tracker roadside-echo)

# The short soak (tools/soak.sh 3600 is the long one). Real time: release pass only.
add_test(NAME soak.short COMMAND bash ${PROJECT_SOURCE_DIR}/tools/soak.sh 90 ${PROJECT_BINARY_DIR}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(soak.short PROPERTIES LABELS soak TIMEOUT 300)
