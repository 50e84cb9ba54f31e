add_executable(roadside-eval main.cpp)
target_link_libraries(roadside-eval PRIVATE rt_eval CLI11::CLI11)
rt_warnings(roadside-eval)
