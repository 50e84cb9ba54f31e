# The scenario simulator: scenario files (yaml-cpp), ray casting, Ouster, Velodyne and Hesai packets,
# captures and ground truth, and the embedded simulated packet stream.
rt_library(rt_sim SOURCES
  scenario_yaml.cpp collisions.cpp default_scenario.cpp sensor_model.cpp trajectory.cpp simulator.cpp
  ouster_packets.cpp spin_packets.cpp capture_writer.cpp simulated_stream.cpp
  DEPS rt_core yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
