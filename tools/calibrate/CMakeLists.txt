add_executable(roadside-calibrate main.cpp)
target_link_libraries(roadside-calibrate PRIVATE rt_app rt_calibrate_source)
rt_warnings(roadside-calibrate)
