# Levelling (issue 20): the ground fit on roadside-sim captures of random
# scenes with a known mounting, the tool's fragment through the config loader,
# and the real captures of ../shared/data (skipped when absent).
rt_test(test_calibrate SOURCES test_ground_fit.cpp LIBS rt_calibrate_source rt_config rt_sim LABELS unit)
add_dependencies(test_calibrate roadside-sim roadside-calibrate)
rt_test(test_calibrate_data SOURCES test_ground_fit_data.cpp LIBS rt_calibrate_source LABELS unit)
rt_test(test_calibrate_daemon SOURCES test_calibrate_daemon.cpp LABELS e2e)
add_dependencies(test_calibrate_daemon roadside-tracker roadside-sim)
