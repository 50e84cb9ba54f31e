rt_test(test_config SOURCES test_config.cpp LIBS rt_config LABELS unit)
rt_test(test_config_reference SOURCES test_config_reference.cpp LIBS rt_config LABELS unit)
# No tracked file narrates the history of the work (git keeps it).
add_test(NAME docs.no_history COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/no_history.sh WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.no_history PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
