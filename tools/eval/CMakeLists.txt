add_executable(roadside-eval main.cpp)
target_link_libraries(roadside-eval PRIVATE rt_eval rt_config CLI11::CLI11)
rt_warnings(roadside-eval)
