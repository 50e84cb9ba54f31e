rt_test(test_preprocess SOURCES test_preprocess.cpp test_preprocess_reference.cpp LIBS rt_preprocess LABELS unit)
