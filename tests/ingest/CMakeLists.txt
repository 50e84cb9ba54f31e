rt_test(test_ingest_ouster SOURCES test_ouster.cpp LIBS rt_ingest LABELS ingest)
rt_test(test_ingest_sources SOURCES test_sources.cpp LIBS rt_ingest LABELS ingest)
rt_test(test_ingest_velodyne SOURCES test_velodyne.cpp LIBS rt_ingest LABELS ingest)
rt_test(test_ingest_hesai SOURCES test_hesai.cpp LIBS rt_ingest LABELS ingest)
