# Command-line tools, each in its own folder.
foreach(tool echo sim eval view bench decode calibrate fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tool}/CMakeLists.txt)
    add_subdirectory(${tool})
  endif()
endforeach()
