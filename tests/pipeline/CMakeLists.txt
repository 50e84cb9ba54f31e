rt_test(test_spsc_ring SOURCES test_spsc_ring.cpp LIBS rt_pipeline LABELS pipeline)
rt_test(test_pipeline SOURCES test_pipeline.cpp LIBS rt_pipeline LABELS pipeline)
