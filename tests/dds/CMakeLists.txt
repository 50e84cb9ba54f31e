# In-process DDS tests (a real Cyclone domain on loopback). The allocation
# hook of the benchmarks interposes malloc in this executable only.
rt_test(test_dds_publish SOURCES test_publish_no_alloc.cpp ${PROJECT_SOURCE_DIR}/tools/bench/alloc_counter.cpp
        LIBS rt_dds rt_config LABELS unit)
target_include_directories(test_dds_publish PRIVATE ${PROJECT_SOURCE_DIR}/tools/bench)
rt_test(test_dds_refusals SOURCES test_reader_refusals.cpp LIBS rt_dds rt_config LABELS unit)
# The refused reader in a process of its own (test_dds_refusals starts it).
add_executable(refused_reader refused_reader.cpp)
target_link_libraries(refused_reader PRIVATE rt_dds)
rt_warnings(refused_reader)
add_dependencies(test_dds_refusals refused_reader)
