add_executable(roadside-echo main.cpp)
target_link_libraries(roadside-echo PRIVATE rt_dds rt_record rt_config CLI11::CLI11)
rt_warnings(roadside-echo)
