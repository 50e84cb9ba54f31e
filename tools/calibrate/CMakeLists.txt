add_executable(roadside-calibrate main.cpp)
target_link_libraries(roadside-calibrate PRIVATE rt_calibrate_source rt_config CLI11::CLI11)
rt_warnings(roadside-calibrate)
