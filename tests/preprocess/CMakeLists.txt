rt_test(test_preprocess SOURCES test_preprocess.cpp LIBS rt_preprocess LABELS unit)
