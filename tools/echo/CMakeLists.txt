add_executable(roadside-echo main.cpp)
target_link_libraries(roadside-echo PRIVATE rt_app rt_dds rt_record)
rt_warnings(roadside-echo)
