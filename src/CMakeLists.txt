# One library per room. The algorithm rooms (core, preprocess, detect, track)
# link nothing of the edges: no DDS, sockets, YAML, logging or threads.
foreach(room core preprocess detect track geo ingest sim eval config dds pipeline daemon)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/CMakeLists.txt)
    add_subdirectory(${room})
  endif()
endforeach()
