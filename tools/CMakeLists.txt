# Command-line tools, each in its own folder.
foreach(tool echo sim eval view bench decode calibrate fuzz)
  add_subdirectory(${tool})
endforeach()
