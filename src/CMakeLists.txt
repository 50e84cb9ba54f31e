# One library per room. The algorithm rooms (core, preprocess, detect, track)
# link nothing of the edges: no DDS, sockets, YAML, logging or threads.
foreach(room core calibrate preprocess detect track traffic geo sim eval ingest config dds record pipeline app daemon)
  add_subdirectory(${room})
endforeach()
