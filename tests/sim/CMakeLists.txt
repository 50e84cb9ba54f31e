rt_test(test_sim SOURCES test_ray_geometry.cpp test_trajectory.cpp test_scenario_files.cpp test_packets.cpp test_stream.cpp
  LIBS rt_sim PkgConfig::PCAP nlohmann_json::nlohmann_json LABELS unit)
