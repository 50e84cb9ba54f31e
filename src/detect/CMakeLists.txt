add_library(rt_detect INTERFACE)
target_link_libraries(rt_detect INTERFACE rt_core Eigen3::Eigen)
