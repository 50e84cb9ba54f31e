rt_test(test_config SOURCES test_config.cpp LIBS rt_config LABELS unit)
