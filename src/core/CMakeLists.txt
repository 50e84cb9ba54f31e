add_library(rt_core INTERFACE)
target_include_directories(rt_core INTERFACE ${PROJECT_SOURCE_DIR}/src)
