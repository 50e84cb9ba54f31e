rt_test(test_ingest_ouster SOURCES test_ouster.cpp LIBS rt_ingest LABELS ingest)
rt_test(test_ingest_sources SOURCES test_sources.cpp LIBS rt_ingest LABELS ingest)
