# roadside-bench and the micro-benchmarks. Figures are printed, never asserted.
add_executable(roadside-bench-backbone backbone_bench.cpp)
target_link_libraries(roadside-bench-backbone PRIVATE rt_app rt_daemon)
rt_warnings(roadside-bench-backbone)

find_package(benchmark REQUIRED)
add_executable(bench_observer bench_observer.cpp)
target_link_libraries(bench_observer PRIVATE rt_preprocess rt_track rt_geo benchmark::benchmark)
target_include_directories(bench_observer PRIVATE ${PROJECT_SOURCE_DIR}/tests)
rt_warnings(bench_observer)
# The PCL reference chain: the only translation unit that includes PCL
# (slow to compile). Its headers are SYSTEM so the project's warnings stay on.
find_package(PCL 1.13 REQUIRED COMPONENTS common filters search kdtree segmentation)
add_library(rt_bench_pcl STATIC pcl_reference.cpp)
target_include_directories(rt_bench_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(rt_bench_pcl PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(rt_bench_pcl PUBLIC rt_core PRIVATE ${PCL_LIBRARIES})
rt_warnings(rt_bench_pcl)

# alloc_counter.cpp interposes malloc: benchmark executables only, never a library.
add_executable(roadside-bench roadside_bench.cpp bench_scenarios.cpp traffic_bench.cpp alloc_counter.cpp)
target_link_libraries(roadside-bench PRIVATE rt_app rt_bench_pcl rt_preprocess rt_track rt_traffic rt_geo rt_dds rt_config rt_ingest rt_record
                                             rt_sim CLI11::CLI11 nlohmann_json::nlohmann_json)
rt_warnings(roadside-bench)

# Per-room micro-benchmarks.
add_subdirectory(ingest)

# The live UDP figures: a sender that feeds the daemon's UDP receive path.
add_executable(roadside-udp-replay udp_replay.cpp bench_scenarios.cpp)
target_link_libraries(roadside-udp-replay PRIVATE rt_sim rt_ingest rt_preprocess CLI11::CLI11 PkgConfig::PCAP)
rt_warnings(roadside-udp-replay)
