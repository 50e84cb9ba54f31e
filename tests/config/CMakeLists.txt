rt_test(test_config SOURCES test_config.cpp LIBS rt_config LABELS unit)
rt_test(test_config_reference SOURCES test_config_reference.cpp LIBS rt_config LABELS unit)
