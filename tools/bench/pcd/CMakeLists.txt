# PCD reading figures (read_pcd against PCL's reader, on files PCL writes).
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
add_executable(bench-pcd bench_pcd.cpp)
target_include_directories(bench-pcd SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench-pcd PRIVATE ${PCL_DEFINITIONS} RT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(bench-pcd PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench-pcd PRIVATE rt_ingest ${PCL_LIBRARIES})
rt_warnings(bench-pcd)
