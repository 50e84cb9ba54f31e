rt_test(test_detect SOURCES test_clustering.cpp test_clustering_reference.cpp test_lshape.cpp test_person_split.cpp LIBS rt_detect LABELS unit)
