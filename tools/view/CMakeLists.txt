add_executable(roadside-view main.cpp pcd_points.cpp)
target_link_libraries(roadside-view PRIVATE rt_eval rt_config CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp)
rt_warnings(roadside-view)
