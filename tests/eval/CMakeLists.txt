rt_test(test_eval SOURCES test_metrics.cpp test_eval_io.cpp test_recording_page.cpp test_traffic_eval.cpp LIBS rt_eval LABELS unit)
