# roadside-bench and the micro-benchmarks. Figures are printed, never asserted.
add_executable(roadside-bench-backbone backbone_bench.cpp)
target_link_libraries(roadside-bench-backbone PRIVATE rt_daemon rt_config CLI11::CLI11)
rt_warnings(roadside-bench-backbone)

find_package(benchmark REQUIRED)
add_executable(bench_observer bench_observer.cpp)
target_link_libraries(bench_observer PRIVATE rt_preprocess rt_track rt_geo benchmark::benchmark)
target_include_directories(bench_observer PRIVATE ${PROJECT_SOURCE_DIR}/tests)
rt_warnings(bench_observer)

# Sub-folders with their own CMakeLists.txt (per-room micro-benchmarks).
file(GLOB children LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(child ${children})
  if(IS_DIRECTORY ${child} AND EXISTS ${child}/CMakeLists.txt)
    add_subdirectory(${child})
  endif()
endforeach()
