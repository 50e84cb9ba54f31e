rt_test(test_ingest_ouster SOURCES test_ouster.cpp LIBS rt_ingest LABELS ingest)
rt_test(test_ingest_sources SOURCES test_sources.cpp LIBS rt_ingest LABELS ingest)
rt_test(test_ingest_velodyne SOURCES test_velodyne.cpp LIBS rt_ingest LABELS ingest)
rt_test(test_ingest_hesai SOURCES test_hesai.cpp LIBS rt_ingest LABELS ingest)
rt_test(test_ingest_decoder_memory SOURCES test_decoder_memory.cpp LIBS rt_ingest LABELS ingest)
# The PCD reader against PCL's reader on files PCL's writer makes (PCL only
# here: the daemon does not link it). Its headers are SYSTEM so the project's
# warnings stay on.
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
rt_test(test_ingest_pcd_pcl SOURCES test_pcd_pcl.cpp LIBS rt_ingest ${PCL_LIBRARIES} LABELS ingest)
target_include_directories(test_ingest_pcd_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(test_ingest_pcd_pcl PRIVATE ${PCL_DEFINITIONS})
rt_test(test_ingest_sensor_view SOURCES test_sensor_view.cpp LIBS rt_ingest rt_config nlohmann_json::nlohmann_json yaml-cpp LABELS ingest)
