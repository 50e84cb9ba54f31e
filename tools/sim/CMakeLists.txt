add_executable(roadside-sim main.cpp)
target_link_libraries(roadside-sim PRIVATE rt_sim CLI11::CLI11)
rt_warnings(roadside-sim)
