add_executable(roadside-decode main.cpp)
target_link_libraries(roadside-decode PRIVATE rt_ingest CLI11::CLI11)
rt_warnings(roadside-decode)
install(TARGETS roadside-decode RUNTIME DESTINATION bin)
