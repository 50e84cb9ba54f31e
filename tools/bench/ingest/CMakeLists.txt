add_executable(bench-ingest bench_ingest.cpp)
target_link_libraries(bench-ingest PRIVATE rt_ingest)
target_compile_definitions(bench-ingest PRIVATE RT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rt_warnings(bench-ingest)
