rt_test(test_preprocess SOURCES test_preprocess.cpp test_preprocess_reference.cpp LIBS rt_preprocess LABELS unit)
rt_test(test_background SOURCES test_background.cpp test_background_real.cpp test_background_hold.cpp LIBS rt_preprocess rt_track rt_sim rt_ingest LABELS unit)
